// io::TemporaryFile and the HDF5 writer on it: unpredictable names created exclusively, nothing
// ever written through a link planted or swapped in under the temporary name, and a finished
// file that cannot take its final name kept under a new name instead of deleted.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "gpcddp/io/h5_reader.hpp"
#include "gpcddp/io/h5_writer.hpp"
#include "gpcddp/io/temporary_file.hpp"

namespace fs = std::filesystem;
using namespace gpcddp::io;

namespace {

const std::string kVictimText = "someone else's file\n";

fs::path freshDirectory(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "gpcddp_test_temporary_file" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string contents(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

mode_t permissions(const fs::path& p) {
  struct stat st;
  ::lstat(p.c_str(), &st);
  return st.st_mode & 07777;
}

mode_t currentUmask() {
  const mode_t mask = ::umask(022);
  ::umask(mask);
  return mask;
}

}  // namespace

// "<final>.partial-XXXXXX", six letters or digits, a new regular file of the owner alone while it
// is written, a different name for each file; published with the usual permissions.
TEST(TemporaryFile, NamesAreUnpredictableNewAndPrivateUntilPublished) {
  const fs::path dir = freshDirectory("names"), out = dir / "out.txt";
  std::set<std::string> names;
  for (int i = 0; i < 20; ++i) {
    const TemporaryFile t(out);
    const std::string name = t.path().filename().string();
    ASSERT_EQ(name.rfind("out.txt.partial-", 0), 0u) << name;
    ASSERT_EQ(name.size(), std::string("out.txt.partial-").size() + 6) << name;
    for (char c : name.substr(name.size() - 6)) EXPECT_TRUE(std::isalnum(c)) << name;
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(t.path())));
    EXPECT_EQ(permissions(t.path()), 0600u);
    names.insert(name);
  }
  EXPECT_EQ(names.size(), 20u);
  EXPECT_TRUE(fs::is_empty(dir));  // each removed when destroyed unpublished
  {
    TemporaryFile t(out);
    t.write("result\n");
    ASSERT_TRUE(t.publish(out, false));
  }
  EXPECT_EQ(contents(out), "result\n");
  EXPECT_EQ(permissions(out), 0666u & ~currentUmask());
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

// Someone who lists the directory renames the writer's temporary file away and plants a link to
// another file under its name: HDF5 writes the writer's own file (opened through its
// descriptor), the link is never renamed to the final name, and the finished file is kept.
TEST(TemporaryFile, ALinkSwappedInUnderTheTemporaryNameIsNeverWrittenNorPublished) {
  const fs::path dir = freshDirectory("swapped"), out = dir / "out.h5", victim = dir / "victim.txt",
                 moved = dir / "moved.h5";
  std::ofstream(victim) << kVictimText;
  {
    // Swapped before anything is written: openingName() still opens the file made.
    TemporaryFile t(out);
    fs::rename(t.path(), moved);
    fs::create_symlink(victim, t.path());
    EXPECT_FALSE(t.stillNamed());
    std::ofstream(t.openingName()) << "mine\n";
    EXPECT_EQ(contents(moved), "mine\n");
    EXPECT_EQ(contents(victim), kVictimText);
    EXPECT_THROW(t.publish(out, true), fs::filesystem_error);
    EXPECT_FALSE(fs::exists(fs::symlink_status(out)));
    fs::remove(t.path());
    fs::remove(moved);
  }
  H5Writer w(out);
  fs::rename(w.temporaryPath(), moved);
  fs::create_symlink(victim, w.temporaryPath());
  w.writeVector("/v", Eigen::Vector2d(1, 2));
  try {
    w.commit(true);
    FAIL() << "expected OutputKept";
  } catch (const OutputKept& e) {
    EXPECT_NE(std::string(e.what()).find("was replaced by another file"), std::string::npos)
        << e.what();
    ASSERT_FALSE(e.keptPath().empty()) << e.what();
    EXPECT_EQ(e.keptPath().filename().string().rfind("out.h5.kept-", 0), 0u) << e.keptPath();
    EXPECT_EQ(H5Reader(e.keptPath()).readVector("/v"), Eigen::Vector2d(1, 2));
  }
  EXPECT_EQ(contents(victim), kVictimText);
  EXPECT_FALSE(fs::exists(fs::symlink_status(out)));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(w.temporaryPath())));  // theirs, left alone
}

// A directory made at the final name while the file was written: kept as "<final>.kept-XXXXXX"
// (named by the exception), with and without replaceExisting; no temporary file left.
TEST(TemporaryFile, AFinishedFileIsKeptWhenTheFinalNameBecameADirectory) {
  for (const bool replace : {false, true}) {
    SCOPED_TRACE(replace ? "replaceExisting" : "no replaceExisting");
    const fs::path dir = freshDirectory(replace ? "directory_replace" : "directory"),
                   out = dir / "out.h5";
    fs::path kept;
    {
      H5Writer w(out);
      w.writeVector("/v", Eigen::Vector2d(3, 4));
      fs::create_directory(out);
      try {
        w.commit(replace);
        FAIL() << "expected OutputKept";
      } catch (const OutputKept& e) {
        kept = e.keptPath();
        EXPECT_EQ(dynamic_cast<const OutputAppeared*>(&e) != nullptr, !replace) << e.what();
        EXPECT_NE(std::string(e.what()).find("the finished result is kept in '" + kept.string()),
                  std::string::npos)
            << e.what();
      }
    }
    ASSERT_EQ(kept.parent_path(), dir);
    EXPECT_EQ(kept.filename().string().rfind("out.h5.kept-", 0), 0u) << kept;
    EXPECT_EQ(H5Reader(kept).readVector("/v"), Eigen::Vector2d(3, 4));
    EXPECT_TRUE(fs::is_directory(out) && fs::is_empty(out));
    for (const auto& e : fs::directory_iterator(dir))
      EXPECT_TRUE(e.path() == out || e.path() == kept) << "left behind: " << e.path();
  }
}
