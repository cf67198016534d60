#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <sunfleet/install/paths.hpp>

namespace install = sunfleet::install;

TEST(Install, TheRunningProgramIsThisTest) {
  EXPECT_EQ(install::running_program().filename(), "test_install");
}

TEST(Install, SharedFilesAreFoundBesideTheProgramOrWhereTheEnvironmentSays) {
  ::unsetenv("SUNFLEET_SHARE_DIR");
  EXPECT_EQ(std::filesystem::weakly_canonical(install::share_dir()),
            std::filesystem::weakly_canonical(std::filesystem::path(SUNFLEET_SHARE_DIR)));
  EXPECT_EQ(install::share_file("default_camera.json").filename(), "default_camera.json");
  ::setenv("SUNFLEET_SHARE_DIR", "/nonexistent/share", 1);
  EXPECT_EQ(install::share_dir(), "/nonexistent/share");
  try {
    install::share_file("default_camera.json");
    ADD_FAILURE() << "found a file in a folder that does not exist";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/share/default_camera.json"), std::string::npos) << e.what();
  }
  ::unsetenv("SUNFLEET_SHARE_DIR");
}
