// The one-way house as a fact: every file of a layer of src/claydem/ includes only headers
// of its own layer and of the layers it links (CMakeLists.txt's CLAYDEM_LAYER_<layer>_DEPS,
// followed transitively), so that an include going upwards fails here even where it would
// still link.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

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
    for (const auto& e : fs::directory_iterator(dir)) {
      if (!e.is_regular_file()) continue;
      ++files;
      std::ifstream in(e.path());
      std::string line;
      std::smatch m;
      while (std::getline(in, line)) {
        if (!std::regex_search(line, m, inc_re)) continue;
        EXPECT_TRUE(allowed.count(m[1].str()))
            << e.path().filename() << " of layer " << layer << " includes " << m[1].str();
      }
    }
  }
  EXPECT_GT(files, 100);
}

}  // namespace
}  // namespace claydem
