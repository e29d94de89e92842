// The Linux restart-record file: read/write/clear round trip, the atomic
// replace (a left-over temp file never shadows the record), missing file =
// empty, failures counted, the boot id parse.
#include "file_restart_store.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

namespace bins::hal_linux {
namespace {

class TempDir {
 public:
  TempDir() {
    std::string t = ::testing::TempDir() + "restart_store_XXXXXX";
    path_ = ::mkdtemp(t.data()) != nullptr ? t : "";
  }
  ~TempDir() {
    if (!path_.empty()) (void)std::system(("rm -rf '" + path_ + "'").c_str());
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(FileRestartStore, MissingRecordIsEmptyAndWriteReadsBack) {
  TempDir d;
  ASSERT_FALSE(d.path().empty());
  const std::string rec = d.path() + "/sub/restart.rec";  // the directory is created
  FileRestartStore s(rec.c_str());
  ASSERT_TRUE(s.ok());
  std::array<std::uint8_t, 64> buf{};
  std::size_t n = 99;
  EXPECT_EQ(s.read(buf.data(), buf.size(), n), hal::Status::kEmpty);
  EXPECT_EQ(n, 0u);
  const std::array<std::uint8_t, 5> a{1, 2, 3, 4, 5};
  ASSERT_EQ(s.write(a.data(), a.size()), hal::Status::kOk);
  ASSERT_EQ(s.read(buf.data(), buf.size(), n), hal::Status::kOk);
  ASSERT_EQ(n, a.size());
  EXPECT_EQ(std::memcmp(buf.data(), a.data(), n), 0);
  struct stat st {};
  ASSERT_EQ(::stat(rec.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u) << "owner only";
  EXPECT_NE(::access((rec + ".tmp").c_str(), F_OK), 0) << "the temp file was renamed over the record";
  EXPECT_EQ(s.clear(), hal::Status::kOk);
  EXPECT_EQ(s.read(buf.data(), buf.size(), n), hal::Status::kEmpty);
  EXPECT_EQ(s.clear(), hal::Status::kOk) << "clearing nothing is fine";
  EXPECT_EQ(s.counters().writes, 1u);
  EXPECT_EQ(s.counters().reads, 1u);
  EXPECT_EQ(s.counters().read_empty, 2u);
}

TEST(FileRestartStore, TornTempFileNeverShadowsTheRecord) {
  TempDir d;
  const std::string rec = d.path() + "/restart.rec";
  FileRestartStore s(rec.c_str());
  const std::array<std::uint8_t, 3> a{7, 8, 9};
  ASSERT_EQ(s.write(a.data(), a.size()), hal::Status::kOk);
  write_text(rec + ".tmp", "torn");  // a crash between write and rename
  std::array<std::uint8_t, 16> buf{};
  std::size_t n = 0;
  ASSERT_EQ(s.read(buf.data(), buf.size(), n), hal::Status::kOk);
  EXPECT_EQ(n, 3u);
  EXPECT_EQ(buf[0], 7);
  const std::array<std::uint8_t, 2> b{4, 2};
  ASSERT_EQ(s.write(b.data(), b.size()), hal::Status::kOk) << "the next write truncates the leftover";
  ASSERT_EQ(s.read(buf.data(), buf.size(), n), hal::Status::kOk);
  EXPECT_EQ(n, 2u);
}

TEST(FileRestartStore, FailuresAreCountedNotFatal) {
  TempDir d;
  const std::string rec = d.path() + "/restart.rec";
  FileRestartStore s(rec.c_str());
  std::array<std::uint8_t, 4> buf{};
  std::size_t n = 0;
  write_text(rec, "longer than four bytes");
  EXPECT_EQ(s.read(buf.data(), buf.size(), n), hal::Status::kError) << "a record larger than the buffer";
  EXPECT_EQ(s.counters().read_errors, 1u);
  FileRestartStore nodir((d.path() + "/no/such/dir/restart.rec").c_str());
  EXPECT_EQ(nodir.write(buf.data(), buf.size()), hal::Status::kError);
  EXPECT_EQ(nodir.counters().write_errors, 1u);
  EXPECT_NE(nodir.counters().last_errno, 0);
  std::array<std::uint8_t, hal::kRestartStoreMaxBytes + 1> big{};
  EXPECT_EQ(s.write(big.data(), big.size()), hal::Status::kInvalid);
  FileRestartStore relative("restart.rec");
  EXPECT_FALSE(relative.ok());
  EXPECT_EQ(relative.write(buf.data(), buf.size()), hal::Status::kInvalid);
  FileRestartStore empty("");
  EXPECT_FALSE(empty.ok());
}

TEST(FileRestartStore, BootIdFromTheKernelAndFromAFile) {
  TempDir d;
  FileRestartStore real((d.path() + "/r.rec").c_str());
  hal::BootId id{};
  ASSERT_EQ(real.boot_id(id), hal::Status::kOk) << "/proc/sys/kernel/random/boot_id";
  EXPECT_NE(id, hal::BootId{});
  const std::string f = d.path() + "/boot_id";
  write_text(f, "0123abcd-4567-89ef-ABCD-0123456789ab\n");
  FileRestartStore s((d.path() + "/r.rec").c_str(), f.c_str());
  ASSERT_EQ(s.boot_id(id), hal::Status::kOk);
  EXPECT_EQ(id[0], 0x01);
  EXPECT_EQ(id[3], 0xcd);
  EXPECT_EQ(id[8], 0xAB);
  EXPECT_EQ(id[15], 0xab);
  write_text(f, "not a uuid");
  FileRestartStore bad((d.path() + "/r.rec").c_str(), f.c_str());
  EXPECT_EQ(bad.boot_id(id), hal::Status::kError);
  FileRestartStore missing((d.path() + "/r.rec").c_str(), (d.path() + "/none").c_str());
  EXPECT_EQ(missing.boot_id(id), hal::Status::kError);
}

TEST(FileRestartStore, BootIdParserRejectsMalformedText) {
  hal::BootId id{};
  const std::string good = "0123abcd-4567-89ef-abcd-0123456789ab";
  EXPECT_TRUE(parse_boot_id(good.data(), good.size(), id));
  for (const std::string& s : {std::string("0123abcd-4567-89ef-abcd-0123456789a"),    // short
                               std::string("0123abcd-4567-89ef-abcd-0123456789abc"),  // long
                               std::string("0123abcd_4567-89ef-abcd-0123456789ab"),   // separator
                               std::string("0123abcg-4567-89ef-abcd-0123456789ab"),   // not hex
                               std::string("")}) {
    EXPECT_FALSE(parse_boot_id(s.data(), s.size(), id)) << s;
  }
}

}  // namespace
}  // namespace bins::hal_linux
