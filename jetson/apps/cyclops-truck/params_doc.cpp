// Writes docs/params.md from the modules' spec tables, or checks that it is current:
//   cyclops-params-doc docs/params.md           (regenerates it)
//   cyclops-params-doc --check docs/params.md   (exit 1 if it differs)

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "cyclops/truck/params_loader.hpp"

int main(int argc, char** argv) {
  const bool check = argc == 3 && std::strcmp(argv[1], "--check") == 0;
  if (argc != 2 && !check) {
    std::fprintf(stderr, "usage: cyclops-params-doc [--check] docs/params.md\n");
    return 2;
  }
  const std::string path = argv[argc - 1];
  std::ostringstream generated;
  cyclops::truck::WriteParamsMarkdown(generated);
  if (check) {
    std::ifstream in(path);
    std::ostringstream current;
    current << in.rdbuf();
    if (!in || current.str() != generated.str()) {
      std::fprintf(stderr,
                   "%s differs from what the parameter spec tables generate: regenerate it with "
                   "`cmake --build build/host --target cyclops-params-doc && "
                   "build/host/jetson/apps/cyclops-truck/cyclops-params-doc docs/params.md` "
                   "and commit it\n",
                   path.c_str());
      return 1;
    }
    return 0;
  }
  std::ofstream out(path);
  out << generated.str();
  return out ? 0 : 1;
}
