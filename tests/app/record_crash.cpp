// Crash test: SIGKILL a real-time `tangible record` mid-take, recover its journal, and check that at most
// the last second of the take is lost (issue 9: "takes survive a crash").
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <string>
#include <thread>

#include "io/gltf_import.h"
#include "record_support.h"

using namespace tangible;

TEST_CASE("a killed recording loses at most the last second", "[record][crash]") {
  REQUIRE(std::filesystem::exists(test::tangible_exe()));
  const auto dir = test::scratch_dir("record_crash");
  const auto rig = test::source_dir() / "assets/dragon.glb";
  REQUIRE(std::filesystem::exists(rig));
  const auto plan = dir / "plan.json";
  const auto journal = dir / "session.journal";
  auto reduce =
      test::run_tangible("reduce " + test::quote(rig) + " --max-samples 8 -q -o " + test::quote(plan));
  INFO(reduce.output);
  REQUIRE(reduce.status == 0);

  int fds[2];
  REQUIRE(pipe(fds) == 0);
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    dup2(fds[1], 1);
    close(fds[0]);
    const std::string exe = test::tangible_exe().string(), r = rig.string(), p = plan.string(),
                      j = journal.string(), o = (dir / "never.glb").string();
    execl(exe.c_str(), exe.c_str(), "record", r.c_str(), "--plan", p.c_str(), "--simulate", "--realtime",
          "--progress", "--seconds", "60", "--journal", j.c_str(), "-o", o.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fds[1]);
  // Read "journaled T s" lines until the take is about 3 s old, then kill without warning.
  FILE* out = fdopen(fds[0], "r");
  char line[256];
  double last = -1;
  auto last_line_at = std::chrono::steady_clock::now();
  while (fgets(line, sizeof line, out)) {
    double t = 0;
    if (std::sscanf(line, "journaled %lf", &t) == 1) {
      last = t;
      last_line_at = std::chrono::steady_clock::now();
      if (t >= 3.0) break;
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(180));  // kill between two flushes
  const auto killed_at = std::chrono::steady_clock::now();
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  fclose(out);
  REQUIRE(WIFSIGNALED(status));
  REQUIRE(last >= 3.0);
  // Take time when killed (real-time run): the last reported flush plus the wall time since.
  const double at_kill = last + std::chrono::duration<double>(killed_at - last_line_at).count();

  const auto recovered = dir / "recovered.glb";
  auto rec = test::run_tangible("record " + test::quote(rig) + " --recover " + test::quote(journal) + " -o " +
                                test::quote(recovered));
  INFO(rec.output);
  REQUIRE(rec.status == 0);
  auto back = io::import_gltf(recovered.string());
  REQUIRE(back.ok());
  const Clip* take = nullptr;
  for (const Clip& c : back->clips)
    if (c.name == "live take") take = &c;
  REQUIRE(take != nullptr);
  const double lost = at_kill - take->duration;
  std::printf("crash test: killed at take time %.3f s, recovered %.3f s, lost %.3f s\n", at_kill,
              take->duration, lost);
  CHECK(take->duration >= last - 1e-6);  // everything reported as journaled is there
  CHECK(lost <= 1.0);
}
