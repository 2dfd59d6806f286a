// neutral_curve SCENE.yaml [--out DIR] [--set KEY=VALUE ...]
// Exit status: 0 success, 1 a solve or continuation failed, 2 bad input.
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "neutral/base/base_state.hpp"
#include "neutral/scene/scene.hpp"

int main(int argc, char** argv) {
  std::string scene_path, out_dir;
  std::vector<std::string> sets;
  bool show_schema = false;
  std::string kinds;
  for (const auto& k : nc::scene_kinds()) kinds += "  " + k.name + ": " + k.summary + "\n";
  CLI::App app{"neutral_curve: continuation and stability of channel flows (Wang, Jackson & Sundaresan 1997)"};
  app.footer("Scene kinds (the `scene:` key):\n" + kinds +
             "\nEvery key, its default, range and meaning: docs/scenes.md, or neutral_curve --keys.\n"
             "Examples: yaml/*.yaml. Exit status: 0 done, 1 a solver failed, 2 bad input.");
  app.add_option("scene", scene_path, "scene file (YAML)");
  app.add_option("--out", out_dir, "output directory (default out/<scene file stem>/)");
  app.add_option("--set", sets, "replace the value at a dotted key path, e.g. --set wall.e_w=0.97")->take_all();
  app.add_flag("--keys", show_schema, "print every scene key with its default, range and help, and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (show_schema) {
    std::cout << nc::describe_schema();
    return 0;
  }
  if (scene_path.empty()) {
    std::cerr << "error: no scene file given (neutral_curve --help)\n";
    return 2;
  }
  nc::SceneInput input;
  try {
    input = nc::read_scene(scene_path, sets);
  } catch (const nc::ConfigError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  if (out_dir.empty()) out_dir = "out/" + std::filesystem::path(scene_path).stem().string();
  const nc::OutputDir out(out_dir);
  const nc::SceneKind* kind = nc::find_scene_kind(input.kind);
  try {
    const int status = kind->run(input, out, std::cout);
    std::cout << "wrote";
    for (const auto& f : out.written())
      if (f.size() < 3 || f.substr(f.size() - 3) != ".gp") std::cout << " " << f;
    std::cout << "\n";
    return status;
  } catch (const nc::SolveError& e) {
    std::cerr << scene_path << ": failed: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << scene_path << ": failed: " << e.what() << "\n";
    return 1;
  }
}
