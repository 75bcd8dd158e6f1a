#include "drnsim/sweep/mpi_session.h"

#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#include "work_protocol.h"

namespace drnsim::sweep {
namespace {

bool HasEnv(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0';
}

int EnvInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return fallback;
  char* end = nullptr;
  long x = std::strtol(v, &end, 10);
  return end != v && *end == '\0' ? static_cast<int>(x) : fallback;
}

}  // namespace

bool LaunchedByMpi() {
  return HasEnv("OMPI_COMM_WORLD_SIZE") || HasEnv("PMIX_RANK") || HasEnv("PMI_SIZE");
}

int LauncherRank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"}) {
    int r = EnvInt(name, -1);
    if (r >= 0) return r;
  }
  return 0;
}

MpiSession::MpiSession() {
  if (!LaunchedByMpi()) return;
  int provided = MPI_THREAD_SINGLE;
  if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS)
    throw std::runtime_error("MPI_Init_thread failed");
  active_ = true;
  serialized_ = provided >= MPI_THREAD_SERIALIZED;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (active_) MPI_Finalize();
}

void MpiSession::Abort(int code) const {
  if (active_) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

namespace internal {
namespace {

constexpr int kTagRequest = 101;  // int64: units finished since the last request
constexpr int kTagUnit = 102;     // int[2]: point, run (−1, −1: no unit left)
constexpr int kTagDone = 103;     // char[]: the rank's final report (JSON)

// Waits for `request` without spinning inside MPI: test, then sleep briefly.
void WaitLightly(MPI_Request* request) {
  for (int flag = 0;;) {
    MPI_Test(request, &flag, MPI_STATUS_IGNORE);
    if (flag) return;
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
}

}  // namespace

int WorkServer::Poll(const std::function<bool(Unit*)>& next, int64_t* finished) {
  for (int handled = 0;; ++handled) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (!flag) return handled;
    if (status.MPI_TAG == kTagRequest) {
      int64_t done = 0;
      MPI_Recv(&done, 1, MPI_INT64_T, status.MPI_SOURCE, kTagRequest, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
      *finished += done;
      Unit u;
      int reply[2] = {-1, -1};
      if (next(&u)) {
        reply[0] = u.point;
        reply[1] = u.run;
      }
      // Two ints go eagerly: the send completes without the requester's help.
      MPI_Send(reply, 2, MPI_INT, status.MPI_SOURCE, kTagUnit, MPI_COMM_WORLD);
    } else if (status.MPI_TAG == kTagDone) {
      int count = 0;
      MPI_Get_count(&status, MPI_CHAR, &count);
      std::string text(static_cast<size_t>(count), '\0');
      MPI_Recv(text.data(), count, MPI_CHAR, status.MPI_SOURCE, kTagDone, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
      reports_.push_back(std::move(text));
    } else {
      throw std::logic_error("drnsim sweep: unexpected MPI message tag");
    }
  }
}

bool WorkClient::Next(int64_t finished, Unit* unit) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (exhausted_) return false;
  MPI_Request request;
  int reply[2] = {-1, -1};
  MPI_Irecv(reply, 2, MPI_INT, 0, kTagUnit, MPI_COMM_WORLD, &request);
  MPI_Send(&finished, 1, MPI_INT64_T, 0, kTagRequest, MPI_COMM_WORLD);
  WaitLightly(&request);
  if (reply[0] < 0) {
    exhausted_ = true;
    return false;
  }
  unit->point = reply[0];
  unit->run = reply[1];
  return true;
}

void WorkClient::Done(const std::string& report) {
  MPI_Request request;
  MPI_Isend(report.data(), static_cast<int>(report.size()), MPI_CHAR, 0, kTagDone, MPI_COMM_WORLD,
            &request);
  WaitLightly(&request);
}

}  // namespace internal
}  // namespace drnsim::sweep
