#pragma once
// An output file appears whole or not at all, and nothing is written through a link planted at
// a temporary name: it is written to a fresh hidden sibling ("DIR/.NAME.XXXXXX", created with
// O_CREAT | O_EXCL, which never follows a symbolic link) and renamed over the final name
// (rename replaces a link there; it does not write through it).
#include <string>

namespace liraco {

class PendingOutput {
 public:
  // Creates the temporary sibling; throws InputError naming final_path when the path is empty,
  // a folder, or its folder cannot be written.
  explicit PendingOutput(std::string final_path);
  ~PendingOutput();  // removes the temporary unless committed
  PendingOutput(const PendingOutput&) = delete;
  PendingOutput& operator=(const PendingOutput&) = delete;

  const std::string& final_path() const { return final_path_; }
  const std::string& temporary_path() const { return temporary_path_; }
  void write(const std::string& contents);  // appends to the temporary
  // Removes the temporary and keeps its unique name for a library that creates the file itself
  // exclusively (HDF5's H5F_ACC_EXCL): a link planted there in between makes that creation fail.
  void release_name();
  void commit();  // renames the temporary into place

 private:
  void close_descriptor();
  std::string final_path_;
  std::string temporary_path_;
  int fd_ = -1;
  bool committed_ = false;
};

// Throws InputError naming `final_path` unless a file can be created beside it (checked before
// long computations, so they do not end in a write that fails).
void check_output_writable(const std::string& final_path);

// Creates `folder` (and its parents) inside an output; throws InputError if it cannot be
// created or is a symbolic link (files written into it would land elsewhere).
void create_output_folder(const std::string& folder);

}  // namespace liraco
