#include "sigel/common/text_file.h"

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "sigel/common/error.h"

namespace sigel {
namespace {

namespace fs = std::filesystem;

// a fresh folder per test
fs::path Folder(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / "sigel_text_file_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string Contents(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// an output folder as the store leaves it
fs::path Store(const fs::path& dir) {
  const fs::path store = dir / "store";
  fs::create_directories(store);
  std::ofstream(store / "sigel.db") << "SQLite format 3" << '\0' << "results";
  std::ofstream(store / "experiment.toml") << "name = \"kept\"\n";
  return store;
}

TEST(OutputPath, RefusesAStoresFilesByNameContentOrLink) {
  const fs::path dir = Folder("store_files");
  const fs::path store = Store(dir);
  for (const char* name : {"sigel.db", "sigel.db-wal", "sigel.db-shm", "sigel.lock", "experiment.toml"}) {
    const std::string path = (store / name).string();
    EXPECT_EQ(ErrorOf([&] { CheckOutputPath(path); }),
              path + ": is a database or a store's file; sigel writes no output over it");
  }
  // a database under any name, and links into the store, however long the chain
  fs::copy_file(store / "sigel.db", dir / "results.bin");
  EXPECT_NE(ErrorOf([&] { CheckOutputPath((dir / "results.bin").string()); }).find("is a database"),
            std::string::npos);
  fs::create_symlink(store / "sigel.db", dir / "best.mp4");
  fs::create_symlink("best.mp4", dir / "again.mp4");
  fs::create_symlink("store/experiment.toml", dir / "report.html");
  const std::string db = fs::canonical(store / "sigel.db").string();
  EXPECT_EQ(ErrorOf([&] { CheckOutputPath((dir / "again.mp4").string()); }),
            (dir / "again.mp4").string() + ": links to " + db +
                ", a database or a store's file; sigel writes no output over it");
  EXPECT_NE(ErrorOf([&] { CheckOutputPath((dir / "report.html").string()); }).find("links to "), std::string::npos);
  // the store's experiment.toml is only the store's beside its database; a report beside it is fine
  std::ofstream(dir / "experiment.toml") << "a user's";
  EXPECT_EQ(ErrorOf([&] { CheckOutputPath((dir / "experiment.toml").string()); }), "");
  EXPECT_EQ(ErrorOf([&] { CheckOutputPath((store / "report.html").string()); }), "");
  EXPECT_EQ(Contents(store / "sigel.db").substr(16), "results");
}

TEST(OutputPath, RefusesFoldersDevicesAndFifosWithoutOpeningThem) {
  const fs::path dir = Folder("kinds");
  EXPECT_EQ(ErrorOf([&] { CheckOutputPath(dir.string(), "the report"); }),
            dir.string() + ": is a directory; give a file name for the report");
  EXPECT_NE(ErrorOf([&] { CheckOutputPath((dir / "missing" / "").string()); }).find("is a directory"),
            std::string::npos);
  EXPECT_EQ(ErrorOf([] { CheckOutputPath(""); }), "an output file name is empty");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  // a FIFO would block the write for ever
  EXPECT_NE(ErrorOf([&] { WriteTextFile((dir / "fifo").string(), "x"); }).find("is not a regular file"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { CheckOutputPath("/dev/null"); }).find("is not a regular file"), std::string::npos);
}

TEST(WriteTextFile, WritesWhereALinkLeadsAndKeepsTheLink) {
  const fs::path dir = Folder("links");
  std::ofstream(dir / "real.html") << "old";
  fs::create_symlink("real.html", dir / "report.html");
  WriteTextFile((dir / "report.html").string(), "new");
  EXPECT_TRUE(fs::is_symlink(dir / "report.html"));
  EXPECT_EQ(Contents(dir / "real.html"), "new");
  // a link to nothing yet creates its target
  fs::create_symlink("created.txt", dir / "dangling.txt");
  WriteTextFile((dir / "dangling.txt").string(), "made");
  EXPECT_EQ(Contents(dir / "created.txt"), "made");
  // nothing else is left in the folder (no temporary file)
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 4);
}

TEST(WriteTextFile, TheStoreWritesItsOwnFileButNoLinkLeadsThere) {
  const fs::path dir = Folder("own");
  const fs::path store = Store(dir);
  WriteTextFile((store / "experiment.toml").string(), "name = \"rewritten\"\n");
  EXPECT_EQ(Contents(store / "experiment.toml"), "name = \"rewritten\"\n");
  fs::create_symlink(store / "experiment.toml", dir / "notes.toml");
  EXPECT_NE(ErrorOf([&] { WriteTextFile((dir / "notes.toml").string(), "x"); }).find("links to "), std::string::npos);
  EXPECT_NE(ErrorOf([&] { WriteTextFile((store / "sigel.db").string(), "x"); }).find("is a database"),
            std::string::npos);
  EXPECT_EQ(Contents(store / "experiment.toml"), "name = \"rewritten\"\n");
  EXPECT_EQ(Contents(store / "sigel.db").substr(16), "results");
}

}  // namespace
}  // namespace sigel
