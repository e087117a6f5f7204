// The front end's files: content types, index.html at /, and nothing outside the folder.
#include "sigel/server/static_files.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tests/server/server_fixture.h"

namespace sigel::server {
namespace {

namespace fs = std::filesystem;

class StaticFilesTest : public testing::ServerTest {};

TEST_F(StaticFilesTest, ServesFilesWithTheirTypes) {
  fs::create_directories(dir_ / "web" / "assets");
  std::ofstream(dir_ / "web" / "index.html") << "<html>";
  std::ofstream(dir_ / "web" / "assets" / "a.css") << "b{}";
  const StaticFiles files((dir_ / "web").string());
  EXPECT_TRUE(files.available());
  EXPECT_EQ(files.Get("/").body, "<html>");
  EXPECT_EQ(files.Get("/index.html").content_type, "text/html; charset=utf-8");
  EXPECT_EQ(files.Get("/assets/a.css").content_type, "text/css; charset=utf-8");
  EXPECT_EQ(ContentType("x.wasm"), "application/wasm");
  EXPECT_EQ(ContentType("x.unknown"), "application/octet-stream");
}

TEST_F(StaticFilesTest, NothingOutsideTheFolder) {
  fs::create_directories(dir_ / "web" / "assets");
  std::ofstream(dir_ / "web" / "index.html") << "<html>";
  std::ofstream(dir_ / "secret") << "s";
  fs::create_symlink(dir_ / "secret", dir_ / "web" / "assets" / "link");
  const StaticFiles files((dir_ / "web").string());
  for (const char* path : {"/../secret", "/assets/../../secret", "/assets/link", "/assets", "/assets/", "//etc/passwd",
                           "/./index.html", "relative", "/assets\\..\\..\\secret"}) {
    EXPECT_EQ(files.Get(path).status, 404) << path;
  }
}

TEST_F(StaticFilesTest, APlainPageWhenTheFrontEndWasNotBuilt) {
  const StaticFiles files((dir_ / "nothing").string());
  EXPECT_FALSE(files.available());
  const StaticFiles::File page = files.Get("/");
  EXPECT_EQ(page.status, 200);
  EXPECT_NE(page.body.find("not built"), std::string::npos);
  EXPECT_EQ(files.Get("/assets/app.js").status, 404);
}

}  // namespace
}  // namespace sigel::server
