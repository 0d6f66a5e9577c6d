// The one-way house as a fact: every file of a layer of src/claydem/ includes only headers
// of its own layer and of the layers it links (CMakeLists.txt's CLAYDEM_LAYER_<layer>_DEPS,
// followed transitively), so that an include going upwards fails here even where it would
// still link; and a package private to a layer (CLAYDEM_LAYER_<layer>_PRIVATE_DEPS) is
// included by that layer alone, through no header another layer includes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace claydem {
namespace {

namespace fs = std::filesystem;

// layer -> the layers it links directly, from CMakeLists.txt
std::map<std::string, std::set<std::string>> layer_deps() {
  std::ifstream in(fs::path(CLAYDEM_SOURCE_DIR) / "CMakeLists.txt");
  std::map<std::string, std::set<std::string>> deps;
  const std::regex layers_re(R"(^set\(CLAYDEM_LAYERS ([a-z ]+)\))");
  const std::regex deps_re(R"(^set\(CLAYDEM_LAYER_([a-z]+)_DEPS (.*)\))");
  const std::regex lib_re(R"(claydem_([a-z]+))");
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, layers_re)) {
      std::istringstream ls(m[1].str());
      std::string l;
      while (ls >> l) deps[l];
    } else if (std::regex_search(line, m, deps_re)) {
      const std::string layer = m[1].str(), rest = m[2].str();
      for (auto it = std::sregex_iterator(rest.begin(), rest.end(), lib_re);
           it != std::sregex_iterator(); ++it)
        deps[layer].insert((*it)[1].str());
    }
  }
  return deps;
}

// layer -> the packages it links PRIVATE, from CMakeLists.txt (and the MPI line)
std::map<std::string, std::set<std::string>> layer_private_packages() {
  std::ifstream in(fs::path(CLAYDEM_SOURCE_DIR) / "CMakeLists.txt");
  std::map<std::string, std::set<std::string>> out;
  const std::regex deps_re(R"(^set\(CLAYDEM_LAYER_([a-z]+)_PRIVATE_DEPS (.*)\))");
  const std::regex mpi_re(R"(target_link_libraries\(claydem_([a-z]+) PRIVATE (MPI)::)");
  const std::regex pkg_re(R"(([A-Za-z0-9_]+)::)");
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, deps_re)) {
      const std::string layer = m[1].str(), rest = m[2].str();
      for (auto it = std::sregex_iterator(rest.begin(), rest.end(), pkg_re);
           it != std::sregex_iterator(); ++it) {
        std::string pkg = (*it)[1].str();
        if (pkg == "PkgConfig") continue;
        out[layer].insert(pkg);
      }
      for (const char* pc : {"CAIRO", "PNG", "NLOPT"})
        if (rest.find(std::string("PkgConfig::") + pc) != std::string::npos) out[layer].insert(pc);
    } else if (std::regex_search(line, m, mpi_re)) {
      out[m[1].str()].insert(m[2].str());
    }
  }
  return out;
}

// The include that brings a package in (the package's name in CMake -> its headers' prefix)
const std::map<std::string, std::string>& package_headers() {
  static const std::map<std::string, std::string> h{
      {"tomlplusplus", "toml++/"}, {"CAIRO", "cairo"}, {"PNG", "png.h"}, {"Eigen3", "Eigen/"},
      {"Qhull", "libqhull"},       {"NLOPT", "nlopt"}, {"MPI", "mpi.h"}};
  return h;
}

fs::path claydem_dir() {
  return fs::path(CLAYDEM_SOURCE_DIR) / "src" / "claydem";
}

std::vector<fs::path> layer_files(const std::string& layer) {
  std::vector<fs::path> files;
  const fs::path dir = claydem_dir() / layer;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  return files;
}

std::set<std::string> reachable(const std::map<std::string, std::set<std::string>>& deps,
                                const std::string& layer) {
  std::set<std::string> seen{layer};
  std::vector<std::string> todo{layer};
  while (!todo.empty()) {
    const std::string l = todo.back();
    todo.pop_back();
    const auto it = deps.find(l);
    if (it == deps.end()) continue;
    for (const auto& d : it->second)
      if (seen.insert(d).second) todo.push_back(d);
  }
  return seen;
}

TEST(House, EveryLayerIncludesOnlyTheLayersItLinks) {
  const auto deps = layer_deps();
  ASSERT_GE(deps.size(), 10u) << "the layers of CMakeLists.txt";
  const std::regex inc_re(R"(^#include "claydem/([a-z_]+)/)");
  int files = 0;
  for (const auto& [layer, direct] : deps) {
    const std::set<std::string> allowed = reachable(deps, layer);
    const fs::path dir = fs::path(CLAYDEM_SOURCE_DIR) / "src" / "claydem" / layer;
    ASSERT_TRUE(fs::is_directory(dir)) << dir;
    for (const auto& path : layer_files(layer)) {
      ++files;
      std::ifstream in(path);
      std::string line;
      std::smatch m;
      while (std::getline(in, line)) {
        if (!std::regex_search(line, m, inc_re)) continue;
        EXPECT_TRUE(allowed.count(m[1].str()))
            << path.filename() << " of layer " << layer << " includes " << m[1].str();
      }
    }
  }
  EXPECT_GT(files, 100);
}

TEST(House, APackagePrivateToALayerStaysInIt) {
  const auto deps = layer_deps();
  const auto priv = layer_private_packages();
  ASSERT_TRUE(priv.count("io") && priv.at("io").count("tomlplusplus")) << "io's toml++ is private";
  ASSERT_TRUE(priv.count("analysis") && priv.at("analysis").count("Eigen3"));
  // the headers that bring a private package in, and the layer that owns them
  std::map<std::string, std::string> exposing;  // "claydem/io/x.h" -> its package
  for (const auto& [layer, direct] : deps) {
    for (const auto& path : layer_files(layer)) {
      std::ifstream in(path);
      std::string line;
      while (std::getline(in, line)) {
        if (line.rfind("#include <", 0) != 0) continue;
        for (const auto& [pkg, prefix] : package_headers()) {
          if (line.compare(10, prefix.size(), prefix) != 0) continue;
          const bool mine = priv.count(layer) && priv.at(layer).count(pkg);
          EXPECT_TRUE(mine) << path.filename() << " of layer " << layer << " includes " << pkg
                            << ", which is not a private package of " << layer;
          if (path.extension() == ".h")
            exposing["claydem/" + fs::relative(path, claydem_dir()).string()] = pkg;
        }
      }
    }
  }
  EXPECT_FALSE(exposing.empty()) << "io's cairo_canvas.h includes cairo.h";
  for (const auto& [layer, direct] : deps) {
    for (const auto& path : layer_files(layer)) {
      std::ifstream in(path);
      std::string line;
      while (std::getline(in, line)) {
        for (const auto& [header, pkg] : exposing) {
          if (line.find("\"" + header + "\"") == std::string::npos) continue;
          EXPECT_EQ(header.substr(8, layer.size() + 1), layer + "/")
              << path.filename() << " of layer " << layer << " includes " << header
              << ", which brings in " << pkg << ", private to its layer";
        }
      }
    }
  }
}

}  // namespace
}  // namespace claydem
