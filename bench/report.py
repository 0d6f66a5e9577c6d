#!/usr/bin/env python3
"""Merges claydem_peers_bench JSON runs and compares with the peers' published figures.

   python3 bench/report.py --runs DIR --peers /work/shared/peers/README.md --out FILE.json
                           [--command "how the runs were made"]

DIR holds one JSON per run (any name; a <name>.busy file beside it may give the machine's
busy fraction before the run). A run is CONTENDED when its process CPU time / wall time
< 0.9 x threads (someone else had the cores); the medians use the uncontended runs only
(all runs when none is clean), and the table says how many were clean. The peers' figures (LAMMPS, LIGGGHTS,
YADE particle-steps/s, peak RSS) are parsed from section 7 of the peers' README; the peer
codes themselves are not run. Prints a markdown table (ratio = claydem / peer, > 1 means
claydem is faster) and writes every run, the medians and the matched peer figures to FILE.
"""
import argparse, datetime, glob, json, os, platform, re, statistics, subprocess


def peers_table(readme):
    """Rows of the README's section 7 table: dicts keyed by code, problem, n, steps, threads."""
    text = open(readme).read()
    sec = text.split("## 7.", 1)[1].split("\n## ", 1)[0]
    rows = []
    for line in sec.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 11 or cells[0] not in ("LAMMPS", "LIGGGHTS", "YADE"):
            continue
        m = re.match(r"(\d+)\s+(MPI|OMP)", cells[4])
        rows.append(dict(code=cells[0], problem=cells[1], n=int(cells[2]), steps=int(cells[3]),
                         procs=cells[4], threads=int(m.group(1)), runs=int(cells[5]),
                         loop=cells[6], s_per_step=float(cells[7]),
                         pss=float(cells[8]), rss_mib=float(cells[9]), end_state=cells[10]))
    return rows


def machine():
    model = "?"
    for line in open("/proc/cpuinfo"):
        if line.startswith("model name"):
            model = line.split(":", 1)[1].strip()
            break
    mem = 0
    for line in open("/proc/meminfo"):
        if line.startswith("MemTotal"):
            mem = int(line.split()[1]) // 1024
    return dict(nproc=os.cpu_count(), cpu_model=model, mem_mib=mem, kernel=platform.release())


def git_commit(repo):
    """HEAD at report time and whether src/ had uncommitted edits (read-only git calls)."""
    try:
        head = subprocess.run(["git", "-C", repo, "rev-parse", "HEAD"], capture_output=True,
                              text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", repo, "status", "--porcelain", "--", "src"],
                               capture_output=True, text=True, check=True).stdout.strip() != ""
        return dict(head=head, src_dirty=dirty)
    except Exception:
        return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", required=True)
    ap.add_argument("--peers", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--command", default="")
    a = ap.parse_args()

    groups = {}
    for fn in sorted(glob.glob(os.path.join(a.runs, "*.json"))):
        j = json.load(open(fn))
        busy = fn[:-5] + ".busy"
        for r in j["runs"]:
            r["peak_rss_mib"] = j["peak_rss_mib"]
            r["bytes_per_particle_rss"] = j["bytes_per_particle_rss"]
            r["bytes_per_particle_public_state"] = j["bytes_per_particle_public_state"]
            if os.path.exists(busy):
                r["machine_busy_before"] = float(open(busy).read())
            r["source"] = os.path.basename(fn)
            r["cpu_per_wall"] = r["cpu_s"] / r["loop_s"]
            r["contended"] = r["cpu_per_wall"] < 0.9 * j["threads"]
        key = (j["problem"], j["n"], j["steps"], j["threads"], j["damping"])
        g = groups.setdefault(key, dict(problem=j["problem"], n=j["n"], steps=j["steps"],
                                        threads=j["threads"], damping=j["damping"], dt=j["dt"],
                                        runs=[]))
        g["runs"].extend(j["runs"])

    peers = peers_table(a.peers)
    order = {"p3": 0, "p1": 1, "p2": 2}
    configs = []
    for key in sorted(groups, key=lambda k: (order[k[0]], k[4].startswith("viscous"), k[1], k[3])):
        g = groups[key]
        clean = [r for r in g["runs"] if not r["contended"]]
        g["clean_runs"] = len(clean)
        runs = clean if clean else g["runs"]
        loops = [r["loop_s"] for r in runs]
        med = statistics.median(loops)
        g["median_loop_s"] = med
        g["median_particle_steps_per_s"] = g["n"] * g["steps"] / med
        g["all_particle_steps_per_s"] = [r["particle_steps_per_s"] for r in runs]
        g["contended_particle_steps_per_s"] = [r["particle_steps_per_s"] for r in g["runs"]
                                               if r["contended"]]
        g["peak_rss_mib"] = max(r["peak_rss_mib"] for r in runs)
        g["bytes_per_particle_rss"] = max(r["bytes_per_particle_rss"] for r in runs)
        g["bytes_per_particle_public_state"] = max(r["bytes_per_particle_public_state"] for r in runs)
        last = runs[-1]
        g["z_end"] = last["z"]
        g["rebuilds"] = last["rebuilds"]
        prob = g["problem"].upper()
        match = {}
        for p in peers:
            if p["n"] != g["n"] or p["threads"] != g["threads"]:
                continue
            if prob == "P2" and p["problem"] in ("P2", "P2NM"):
                # LAMMPS: central bonds; YADE: the no-moment variant is the fair one
                if p["code"] == "YADE" and p["problem"] != "P2NM":
                    continue
            elif p["problem"] != prob:
                continue
            match[p["code"]] = dict(p, ratio=g["median_particle_steps_per_s"] / p["pss"])
        g["peers"] = match
        configs.append(g)

    def fmt(x):
        return "%.3g" % x

    head = ("| problem | N | steps | threads | claydem particle-steps/s median (runs) | z end | "
            "rebuilds | peak RSS MiB | B/particle (RSS growth / state) | LAMMPS | ratio | "
            "LIGGGHTS | ratio | YADE | ratio |")
    lines = [head, "|" + "---|" * 15]
    for g in configs:
        pname = g["problem"].upper() + (" viscous" if g["damping"].startswith("viscous") else "")
        cells = [pname, str(g["n"]), str(g["steps"]), str(g["threads"]),
                 "%s (%s; %d/%d clean)" % (fmt(g["median_particle_steps_per_s"]),
                                           ", ".join(fmt(v) for v in g["all_particle_steps_per_s"]),
                                           g["clean_runs"], len(g["runs"])),
                 "%.4f" % g["z_end"], str(g["rebuilds"]), "%.1f" % g["peak_rss_mib"],
                 "%.0f / %.0f" % (g["bytes_per_particle_rss"], g["bytes_per_particle_public_state"])]
        for code in ("LAMMPS", "LIGGGHTS", "YADE"):
            p = g["peers"].get(code)
            if p:
                tag = " (P2NM)" if p["problem"] == "P2NM" else ""
                cells += [fmt(p["pss"]) + tag, "%.2f" % p["ratio"]]
            else:
                cells += ["-", "-"]
        lines.append("| " + " | ".join(cells) + " |")
    print()
    print("Peers' figures: /work/shared/peers/README.md section 7 (published, measured on the peers'")
    print("2-core machine; peer codes not installed or run here). Peers' threads = 1 or 2 MPI ranks")
    print("(LAMMPS, LIGGGHTS) or OpenMP threads (YADE). ratio = claydem / peer (> 1: claydem faster).")
    print("P2 peers: LAMMPS = central harmonic bonds; YADE = P2NM (no-moment contact bond).")
    print("claydem median over uncontended runs (cpu/wall >= 0.9 x threads); the parentheses list")
    print("those runs. 'viscous' rows: claydem with a normal dashpot (beta 0.18) instead of local damping.")
    print()
    print("\n".join(lines))

    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    out = dict(code="claydem", date=datetime.datetime.now().isoformat(timespec="seconds"),
               command=a.command, git_commit=git_commit(repo), machine=machine(),
               peers_source=os.path.abspath(a.peers) + " section 7 (published figures; peers not run)",
               configs=configs, table_markdown="\n".join(lines))
    with open(a.out, "w") as f:
        json.dump(out, f, indent=2)


if __name__ == "__main__":
    main()
