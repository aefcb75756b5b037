// SIGTERM and SIGINT while `subdiv eval` and `subdiv refine` are writing their output: the
// process ends within a second, its temporary file is gone, and the output file from an
// earlier run is left exactly as it was (nothing else appears beside it).
#include "cli_run.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace subdiv;
using Clock = std::chrono::steady_clock;

namespace {

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The temporary AtomicFile makes beside TARGET (".NAME.tmp..."), once it holds some bytes.
bool temporary_with_data(const fs::path& dir, const std::string& name) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().filename().string().rfind("." + name + ".tmp", 0) == 0 && fs::file_size(e.path(), ec) > 0) return true;
  return false;
}

struct Outcome {
  bool saw_temporary = false;
  double seconds_to_exit = -1;
  int status = 0;
};

// Start subdiv ARGS in DIR, wait until its temporary for NAME has data, send SIG, wait.
Outcome interrupt_while_writing(const std::vector<std::string>& args, const fs::path& dir, const std::string& name,
                                int sig) {
  Outcome o;
  const pid_t pid = test::spawn_subdiv(args, dir);
  EXPECT_GT(pid, 0);
  const auto give_up = Clock::now() + std::chrono::seconds(120);
  while (Clock::now() < give_up && !(o.saw_temporary = temporary_with_data(dir, name))) {
    int st = 0;
    if (::waitpid(pid, &st, WNOHANG) == pid) return o;  // finished before it could be interrupted
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const auto t0 = Clock::now();
  ::kill(pid, sig);
  o.status = test::wait_exit(pid);
  o.seconds_to_exit = std::chrono::duration<double>(Clock::now() - t0).count();
  return o;
}

class CliInterrupt : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(test::subdiv_binary().empty()) << "the subdiv CLI is not built";
    dir = fs::temp_directory_path() / ("subdiv_interrupt_" + std::to_string(::getpid()));
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }

  void check(const std::vector<std::string>& args, const std::string& name, int sig) {
    const std::string earlier = "an earlier run's output, to be kept\n";
    std::ofstream(dir / name) << earlier;
    const Outcome o = interrupt_while_writing(args, dir, name, sig);
    ASSERT_TRUE(o.saw_temporary) << "the command ended before its output was being written";
    EXPECT_TRUE(WIFSIGNALED(o.status) && WTERMSIG(o.status) == sig) << "status " << o.status;
    EXPECT_LT(o.seconds_to_exit, 1.0);
    EXPECT_EQ(read_all(dir / name), earlier);
    int entries = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
      ++entries;
      EXPECT_EQ(e.path().filename(), name) << "left beside the target: " << e.path();
    }
    EXPECT_EQ(entries, 1);
  }
  fs::path dir;
};

}  // namespace

TEST_F(CliInterrupt, TermDuringEvalKeepsTheEarlierOutput) {
  // 6 x 700^2 = 2.9 M points: several seconds of writing.
  check({"eval", test::model("cube.obj"), "--grid", "700", "-o", "out.csv"}, "out.csv", SIGTERM);
}

TEST_F(CliInterrupt, IntDuringEvalKeepsTheEarlierOutput) {
  check({"eval", test::model("cube.obj"), "--grid", "700", "-o", "out.csv"}, "out.csv", SIGINT);
}

TEST_F(CliInterrupt, TermDuringRefineKeepsTheEarlierOutput) {
  // Level 9 of the cube: 1.6 M faces, about 80 MB of OBJ text.
  check({"refine", test::model("cube.obj"), "-l", "9", "-o", "out.obj"}, "out.obj", SIGTERM);
}

TEST_F(CliInterrupt, IntDuringRefineKeepsTheEarlierOutput) {
  check({"refine", test::model("cube.obj"), "-l", "9", "-o", "out.obj"}, "out.obj", SIGINT);
}
