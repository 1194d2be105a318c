#pragma once
// A thin RAII layer over the HDF5 C API: files, groups, chunked deflate-compressed datasets
// written row by row, and attributes. Errors become InputError naming the file.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

#include "liraco/io/pending_output.hpp"

namespace liraco {

class Hdf5Handle {
 public:
  Hdf5Handle() = default;
  Hdf5Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Hdf5Handle() { reset(); }
  Hdf5Handle(Hdf5Handle&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  Hdf5Handle& operator=(Hdf5Handle&& other) noexcept;
  Hdf5Handle(const Hdf5Handle&) = delete;
  Hdf5Handle& operator=(const Hdf5Handle&) = delete;
  hid_t id() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset();

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

class Hdf5File {
 public:
  // Creates a file that must not exist yet (O_EXCL: never through a link); throws InputError
  // naming the path.
  static Hdf5File create_new(const std::string& path);
  // Creates the file at an output's temporary name; close it, then commit the output.
  static Hdf5File create_output(PendingOutput& output);
  static Hdf5File open_read_only(const std::string& path);
  const std::string& path() const { return path_; }
  hid_t id() const { return file_.id(); }
  void flush();
  void close() { file_.reset(); }

  void create_group(const std::string& name);
  bool exists(const std::string& name) const;
  // N-D dataset of doubles or int64, chunked in whole rows (the last axis), deflate 4.
  void create_double_dataset(const std::string& name, const std::vector<hsize_t>& dims);
  void create_int64_dataset(const std::string& name, const std::vector<hsize_t>& dims);
  void create_uint8_dataset(const std::string& name, const std::vector<hsize_t>& dims);
  void write_uint8_row(const std::string& name, std::size_t row, const std::vector<std::uint8_t>& values);
  // Writes one row (the last axis) at the flattened row index.
  void write_double_row(const std::string& name, std::size_t row, const std::vector<double>& values);
  void write_int64_row(const std::string& name, std::size_t row, const std::vector<std::int64_t>& values);
  // Writes a whole dataset of doubles at once (row-major).
  void write_all_doubles(const std::string& name, const std::vector<double>& values);
  std::vector<double> read_doubles(const std::string& name) const;
  // Names of the links directly inside a group, in name order.
  std::vector<std::string> children(const std::string& group) const;
  std::vector<hsize_t> dims(const std::string& name) const;

  void set_attribute(const std::string& object, const std::string& name, const std::string& value);
  void set_attribute(const std::string& object, const std::string& name, double value);
  void set_attribute(const std::string& object, const std::string& name, std::int64_t value);
  void set_attribute(const std::string& object, const std::string& name, const std::vector<double>& values);
  void set_attribute(const std::string& object, const std::string& name, const std::vector<std::string>& values);
  std::string string_attribute(const std::string& object, const std::string& name) const;
  // A numeric attribute of any size, converted to doubles.
  std::vector<double> double_attribute(const std::string& object, const std::string& name) const;

 private:
  Hdf5File(std::string path, Hdf5Handle file) : path_(std::move(path)), file_(std::move(file)) {}
  void create_dataset(const std::string& name, const std::vector<hsize_t>& dims, hid_t type);
  void write_row(const std::string& name, std::size_t row, hid_t type, const void* data, std::size_t count);
  void write_attribute(const std::string& object, const std::string& name, hid_t type, hid_t space, const void* data);

  std::string path_;
  Hdf5Handle file_;
};

}  // namespace liraco
