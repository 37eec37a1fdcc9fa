#pragma once
// The machine's cores, shared by the engine's parallel loops (parallel_for) of every job that runs
// at once. A loop runs on its calling thread and may add up to cores - 1 threads; a server with
// W worker slots would otherwise start up to W x cores threads when its jobs all reach a loop
// (a stability sweep, a maneuver's gravity table), and each slows the others. With a shared
// budget the extra threads of all its jobs together stay at cores - 1, as GNU make's jobserver
// does it: the budget is a pool of tokens, one byte each in a pipe whose read end does not
// block; a loop takes the tokens that are free, without waiting, and puts them back when it ends.
// The pipe is shared with the server's job processes (server/thread_tokens.hpp), so the budget
// holds across them. Without a pool (`scole run`, the tests, the benchmarks) a loop takes every
// core. Results never depend on how many threads a loop gets (parallel_for's contract).

namespace scole::thread_budget {

// From now on (process-wide) loops take their extra threads from the pool in this pipe; (-1, -1)
// returns to no pool. `read_fd` must be non-blocking.
void use_pipe(int read_fd, int write_fd);
// The read end of the pool in use, -1 when none.
int pipe_in_use();

// Up to `wanted` extra threads, without waiting: `wanted` when there is no pool, else the tokens
// that were free (0 when none). What is taken goes back with give_back.
int take(int wanted);
void give_back(int tokens);

// The pipe's token bytes themselves, for the pool's owner (server/thread_tokens.hpp): up to `n`
// read without waiting (how many came), and `n` written back.
int read_tokens(int read_fd, int n);
void write_tokens(int write_fd, int n);

}  // namespace scole::thread_budget
