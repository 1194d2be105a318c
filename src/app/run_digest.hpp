#pragma once
// What a resumable command's checkpoint is keyed by: a rerun resumes only when nothing that
// changes its results differs.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

namespace liraco::app {

// Every option of `command` as parsed, defaults included, but those that cannot change a result
// (--threads, --out, --force), the liraco version, and `data_fingerprint`.
std::uint64_t run_digest(const CLI::App& command, const std::string& data_fingerprint);

}  // namespace liraco::app
