#pragma once
// The processes of one liraco run: the MPI ranks when it was started by mpirun (and built with
// MPI), else this process alone. Rank 0 is the root: it hands out the work, receives every
// result and alone prints and writes; the others compute what they are handed (docs/scale-out.md).
#include <ostream>
#include <string>

#include "liraco/util/task_farm.hpp"

namespace liraco::app {

// MPI_Init_thread when launched by mpirun; on the other ranks stdout and stderr then go to
// /dev/null (error_stream() stays the real stderr).
void start_processes(int& argc, char**& argv);
// Waits for the other ranks without spinning, then MPI_Finalize.
void finish_processes();
// After an error: ends every rank (MPI_Abort) when there are several, so none is left waiting.
[[noreturn]] void abort_processes(int exit_code);

// Under mpirun with several ranks: only landscape, trials, study and calibrate (--global) spread their
// work; any other command would run whole on every rank, so it is refused.
void check_runs_on_processes(const std::string& command);

const TaskFarm& process_farm();
bool is_root_process();
int process_rank();
int process_count();
// Where errors go on every rank: "liraco: error: " then, under MPI, "rank N: ".
std::ostream& error_stream();
const char* rank_prefix();

}  // namespace liraco::app
