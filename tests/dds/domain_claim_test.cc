// DomainClaim: an id is held by one claimer at a time, within a process and across processes,
// released with its holder (also a killed one), and every id taken is an error that says so.
#include "etde/dds/domain_claim.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <vector>

#include "etde/dds/participant.h"

namespace etde::dds {
namespace {

namespace fs = std::filesystem;

class DomainClaimTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("etde-domain-claim-test-" + std::to_string(getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string dir() const { return dir_.string(); }

 private:
  fs::path dir_;
};

TEST_F(DomainClaimTest, SecondClaimOfAHeldIdGetsTheNextAndARelease) {
  auto a = std::make_unique<DomainClaim>(7, dir());
  EXPECT_EQ(a->id(), 7);
  DomainClaim b(7, dir());
  EXPECT_EQ(b.id(), 8);
  EXPECT_TRUE(fs::exists(dir() + "/7.lock"));
  a.reset();
  EXPECT_FALSE(fs::exists(dir() + "/7.lock"));  // removed by its holder
  DomainClaim c(7, dir());
  EXPECT_EQ(c.id(), 7);
}

TEST_F(DomainClaimTest, CyclesFromTheLastIdToTheFirst) {
  DomainClaim a(DomainClaim::kLast, dir());
  DomainClaim b(DomainClaim::kLast, dir());
  EXPECT_EQ(a.id(), DomainClaim::kLast);
  EXPECT_EQ(b.id(), DomainClaim::kFirst);
  DomainClaim out_of_range(DomainClaim::kLast + 5, dir());  // wraps into the range
  EXPECT_GE(out_of_range.id(), DomainClaim::kFirst);
  EXPECT_LE(out_of_range.id(), DomainClaim::kLast);
}

TEST_F(DomainClaimTest, AnotherProcessesClaimIsRespectedAndDiesWithIt) {
  int ready[2], done[2];
  ASSERT_EQ(pipe(ready), 0);
  ASSERT_EQ(pipe(done), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    DomainClaim held(42, dir());
    const char id = static_cast<char>(held.id());
    (void)!write(ready[1], &id, 1);
    char c;
    (void)!read(done[0], &c, 1);  // hold until told; then killed, never releasing by hand
    pause();
    _exit(0);
  }
  char id = 0;
  ASSERT_EQ(read(ready[0], &id, 1), 1);
  EXPECT_EQ(id, 42);
  {
    DomainClaim mine(42, dir());
    EXPECT_EQ(mine.id(), 43);
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  DomainClaim after(42, dir());  // the kernel dropped the dead process's lock
  EXPECT_EQ(after.id(), 42);
  for (int fd : {ready[0], ready[1], done[0], done[1]}) close(fd);
}

TEST_F(DomainClaimTest, EveryIdTakenIsAnErrorNamingTheLockDirectory) {
  std::vector<std::unique_ptr<DomainClaim>> all;
  for (int i = DomainClaim::kFirst; i <= DomainClaim::kLast; ++i)
    all.push_back(std::make_unique<DomainClaim>(i, dir()));
  try {
    DomainClaim one_more(1, dir());
    FAIL() << "claimed id " << one_more.id() << " with every id held";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find(dir()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace etde::dds
