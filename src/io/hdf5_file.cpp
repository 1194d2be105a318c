#include "liraco/io/hdf5_file.hpp"

#include <cstring>

#include "liraco/util/input_error.hpp"

namespace liraco {
namespace {

struct SilenceHdf5 {  // HDF5 prints its own error stack by default; we report one line instead
  SilenceHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const SilenceHdf5 silence_hdf5;

hid_t check(hid_t id, const std::string& path, const std::string& what) {
  if (id < 0) throw InputError(path, "HDF5: cannot " + what);
  return id;
}

void check_status(herr_t status, const std::string& path, const std::string& what) {
  if (status < 0) throw InputError(path, "HDF5: cannot " + what);
}

// Object creation properties without modification times, so reruns give identical files.
Hdf5Handle untimed_properties(hid_t kind, const std::string& path) {
  Hdf5Handle properties(check(H5Pcreate(kind), path, "create properties"), H5Pclose);
  H5Pset_obj_track_times(properties.id(), false);
  return properties;
}

}  // namespace

Hdf5Handle& Hdf5Handle::operator=(Hdf5Handle&& other) noexcept {
  if (this != &other) {
    reset();
    id_ = other.id_;
    close_ = other.close_;
    other.id_ = -1;
  }
  return *this;
}

void Hdf5Handle::reset() {
  if (id_ >= 0 && close_) close_(id_);
  id_ = -1;
}

Hdf5File Hdf5File::create_new(const std::string& path) {
  return Hdf5File(path, Hdf5Handle(check(H5Fcreate(path.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT), path,
                                         "create the file (it exists already, or the folder is not writable)"),
                                   H5Fclose));
}

Hdf5File Hdf5File::create_output(PendingOutput& output) {
  output.release_name();
  return create_new(output.temporary_path());
}

Hdf5File Hdf5File::open_read_only(const std::string& path) {
  return Hdf5File(path, Hdf5Handle(check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), path,
                                         "open the file (not HDF5?)"),
                                   H5Fclose));
}

void Hdf5File::flush() { check_status(H5Fflush(id(), H5F_SCOPE_GLOBAL), path_, "flush"); }

void Hdf5File::create_group(const std::string& name) {
  const Hdf5Handle properties = untimed_properties(H5P_GROUP_CREATE, path_);
  Hdf5Handle group(check(H5Gcreate2(id(), name.c_str(), H5P_DEFAULT, properties.id(), H5P_DEFAULT), path_,
                         "create group " + name),
                   H5Gclose);
}

bool Hdf5File::exists(const std::string& name) const {
  return H5Lexists(id(), name.c_str(), H5P_DEFAULT) > 0;
}

void Hdf5File::create_dataset(const std::string& name, const std::vector<hsize_t>& dims, hid_t type) {
  Hdf5Handle space(check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), path_, "create a dataspace"),
                   H5Sclose);
  Hdf5Handle properties = untimed_properties(H5P_DATASET_CREATE, path_);
  // Whole rows per chunk, as many as fit in ~4096 values (N x 3 point lists need many rows).
  std::vector<hsize_t> chunk(dims.size(), 1);
  chunk.back() = dims.back();
  if (dims.size() >= 2)
    chunk[dims.size() - 2] = std::min<hsize_t>(dims[dims.size() - 2], std::max<hsize_t>(1, 4096 / std::max<hsize_t>(1, dims.back())));
  H5Pset_chunk(properties.id(), static_cast<int>(chunk.size()), chunk.data());
  H5Pset_shuffle(properties.id());
  H5Pset_deflate(properties.id(), 4);
  Hdf5Handle dataset(check(H5Dcreate2(id(), name.c_str(), type, space.id(), H5P_DEFAULT, properties.id(), H5P_DEFAULT),
                           path_, "create dataset " + name),
                     H5Dclose);
}

void Hdf5File::create_double_dataset(const std::string& name, const std::vector<hsize_t>& dims) {
  create_dataset(name, dims, H5T_NATIVE_DOUBLE);
}

void Hdf5File::create_int64_dataset(const std::string& name, const std::vector<hsize_t>& dims) {
  create_dataset(name, dims, H5T_NATIVE_INT64);
}

void Hdf5File::create_uint8_dataset(const std::string& name, const std::vector<hsize_t>& dims) {
  create_dataset(name, dims, H5T_NATIVE_UINT8);
}

void Hdf5File::write_uint8_row(const std::string& name, std::size_t row, const std::vector<std::uint8_t>& values) {
  write_row(name, row, H5T_NATIVE_UINT8, values.data(), values.size());
}

void Hdf5File::write_row(const std::string& name, std::size_t row, hid_t type, const void* data, std::size_t count) {
  Hdf5Handle dataset(check(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), path_, "open dataset " + name), H5Dclose);
  Hdf5Handle space(check(H5Dget_space(dataset.id()), path_, "get a dataspace"), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.id());
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr);
  if (dims.back() != count) throw InputError(path_, "HDF5: row length mismatch in " + name);
  std::vector<hsize_t> start(dims.size(), 0), size(dims.size(), 1);
  std::size_t rest = row;
  for (int axis = rank - 2; axis >= 0; --axis) {
    start[axis] = rest % dims[axis];
    rest /= dims[axis];
  }
  size.back() = dims.back();
  check_status(H5Sselect_hyperslab(space.id(), H5S_SELECT_SET, start.data(), nullptr, size.data(), nullptr), path_,
               "select a row of " + name);
  Hdf5Handle memory(check(H5Screate_simple(1, &size.back(), nullptr), path_, "create a dataspace"), H5Sclose);
  check_status(H5Dwrite(dataset.id(), type, memory.id(), space.id(), H5P_DEFAULT, data), path_, "write " + name);
}

void Hdf5File::write_double_row(const std::string& name, std::size_t row, const std::vector<double>& values) {
  write_row(name, row, H5T_NATIVE_DOUBLE, values.data(), values.size());
}

void Hdf5File::write_int64_row(const std::string& name, std::size_t row, const std::vector<std::int64_t>& values) {
  write_row(name, row, H5T_NATIVE_INT64, values.data(), values.size());
}

std::vector<hsize_t> Hdf5File::dims(const std::string& name) const {
  Hdf5Handle dataset(check(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), path_, "open dataset " + name), H5Dclose);
  Hdf5Handle space(check(H5Dget_space(dataset.id()), path_, "get a dataspace"), H5Sclose);
  std::vector<hsize_t> out(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space.id())));
  H5Sget_simple_extent_dims(space.id(), out.data(), nullptr);
  return out;
}

void Hdf5File::write_all_doubles(const std::string& name, const std::vector<double>& values) {
  Hdf5Handle dataset(check(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), path_, "open dataset " + name), H5Dclose);
  check_status(H5Dwrite(dataset.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), path_,
               "write " + name);
}

std::vector<double> Hdf5File::read_doubles(const std::string& name) const {
  std::size_t count = 1;
  for (hsize_t d : dims(name)) count *= d;
  std::vector<double> values(count);
  Hdf5Handle dataset(check(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), path_, "open dataset " + name), H5Dclose);
  check_status(H5Dread(dataset.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), path_,
               "read " + name);
  return values;
}

std::vector<std::string> Hdf5File::children(const std::string& group) const {
  std::vector<std::string> names;
  if (!exists(group)) return names;
  auto collect = [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->push_back(name);
    return 0;
  };
  check_status(H5Literate_by_name(id(), group.c_str(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect, &names, H5P_DEFAULT),
               path_, "list " + group);
  return names;
}

void Hdf5File::write_attribute(const std::string& object, const std::string& name, hid_t type, hid_t space,
                               const void* data) {
  if (H5Aexists_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT) > 0)
    H5Adelete_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT);
  Hdf5Handle attribute(check(H5Acreate_by_name(id(), object.c_str(), name.c_str(), type, space, H5P_DEFAULT,
                                               H5P_DEFAULT, H5P_DEFAULT),
                             path_, "create attribute " + object + ":" + name),
                       H5Aclose);
  check_status(H5Awrite(attribute.id(), type, data), path_, "write attribute " + name);
}

void Hdf5File::set_attribute(const std::string& object, const std::string& name, const std::string& value) {
  Hdf5Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.id(), std::max<std::size_t>(1, value.size()));
  H5Tset_strpad(type.id(), H5T_STR_NULLPAD);
  Hdf5Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  write_attribute(object, name, type.id(), space.id(), value.empty() ? " " : value.c_str());
}

void Hdf5File::set_attribute(const std::string& object, const std::string& name, double value) {
  Hdf5Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  write_attribute(object, name, H5T_NATIVE_DOUBLE, space.id(), &value);
}

void Hdf5File::set_attribute(const std::string& object, const std::string& name, std::int64_t value) {
  Hdf5Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  write_attribute(object, name, H5T_NATIVE_INT64, space.id(), &value);
}

void Hdf5File::set_attribute(const std::string& object, const std::string& name, const std::vector<double>& values) {
  const hsize_t size = values.size();
  Hdf5Handle space(H5Screate_simple(1, &size, nullptr), H5Sclose);
  write_attribute(object, name, H5T_NATIVE_DOUBLE, space.id(), values.data());
}

void Hdf5File::set_attribute(const std::string& object, const std::string& name, const std::vector<std::string>& values) {
  std::size_t width = 1;
  for (const auto& v : values) width = std::max(width, v.size());
  std::vector<char> packed(width * values.size(), '\0');
  for (std::size_t i = 0; i < values.size(); ++i) std::memcpy(&packed[i * width], values[i].data(), values[i].size());
  Hdf5Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.id(), width);
  H5Tset_strpad(type.id(), H5T_STR_NULLPAD);
  const hsize_t size = values.size();
  Hdf5Handle space(H5Screate_simple(1, &size, nullptr), H5Sclose);
  write_attribute(object, name, type.id(), space.id(), packed.data());
}

std::vector<double> Hdf5File::double_attribute(const std::string& object, const std::string& name) const {
  Hdf5Handle attribute(check(H5Aopen_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), path_,
                             "open attribute " + object + ":" + name),
                       H5Aclose);
  Hdf5Handle type(check(H5Aget_type(attribute.id()), path_, "read the type of " + name), H5Tclose);
  if (H5Tget_class(type.id()) != H5T_FLOAT && H5Tget_class(type.id()) != H5T_INTEGER)
    throw InputError(path_, "attribute " + object + ":" + name + " is not numeric");
  Hdf5Handle space(check(H5Aget_space(attribute.id()), path_, "get a dataspace"), H5Sclose);
  const hssize_t count = H5Sget_simple_extent_npoints(space.id());
  if (count < 0 || count > 1000000) throw InputError(path_, "attribute " + object + ":" + name + " has an unreadable size");
  std::vector<double> values(static_cast<std::size_t>(count));
  check_status(H5Aread(attribute.id(), H5T_NATIVE_DOUBLE, values.data()), path_, "read attribute " + name);
  return values;
}

std::string Hdf5File::string_attribute(const std::string& object, const std::string& name) const {
  Hdf5Handle attribute(check(H5Aopen_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), path_,
                             "open attribute " + object + ":" + name),
                       H5Aclose);
  Hdf5Handle type(H5Aget_type(attribute.id()), H5Tclose);
  std::string value(H5Tget_size(type.id()), '\0');
  check_status(H5Aread(attribute.id(), type.id(), value.data()), path_, "read attribute " + name);
  value.erase(value.find_last_not_of('\0') + 1);
  return value;
}

}  // namespace liraco
