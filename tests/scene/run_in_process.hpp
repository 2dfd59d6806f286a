#pragma once
// Runs a scene file in the test's own process, as the tool would (read, run, commit), so that a
// problem registered by the test is there; a failure is a test failure with the scene's log.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "neutral/scene/output.hpp"
#include "neutral/scene/scene.hpp"

namespace nc::testing {

// Writes into TMPDIR/neutral_<tag> (emptied first) and returns it.
inline std::filesystem::path run_in_process(const std::string& yaml, const std::string& tag,
                                            const std::vector<std::string>& sets = {}) {
  const SceneInput in = read_scene(yaml, sets);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("neutral_" + tag);
  std::filesystem::remove_all(dir);
  OutputDir out(dir.string());
  out.open();
  std::ostringstream log;
  int status = -1;
  try {
    status = find_scene_kind(in.kind)->run(in, out, log);
    out.commit();
  } catch (const std::exception& e) {
    out.discard();
    ADD_FAILURE() << tag << ": " << e.what() << "\n" << log.str();
  }
  EXPECT_EQ(status, 0) << tag << "\n" << log.str();
  return dir;
}

}  // namespace nc::testing
