#include "src/run/checkpoint.h"

#include "src/input/input_error.h"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <type_traits>

namespace magchain {

namespace {

constexpr int format_version = 8;

// HDF5 type of one element of T: the native numeric types by name, anything else (structs,
// bool) as its bytes.
template <typename T> hid_t element_type() {
  if constexpr (std::is_same_v<T, double>)
    return H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, float>)
    return H5T_NATIVE_FLOAT;
  else if constexpr (std::is_integral_v<T> && std::is_signed_v<T> && sizeof(T) == 8)
    return H5T_NATIVE_INT64;
  else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T> && sizeof(T) == 8)
    return H5T_NATIVE_UINT64;
  else if constexpr (std::is_same_v<T, std::int32_t>)
    return H5T_NATIVE_INT32;
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return H5T_NATIVE_UINT32;
  else
    return H5T_NATIVE_UCHAR;
}
template <typename T> hsize_t elements(std::size_t count) {
  return element_type<T>() == H5T_NATIVE_UCHAR && !std::is_same_v<T, unsigned char>
             ? count * sizeof(T)
             : count;
}

// Writes each value as a chunked dataset with HDF5's Fletcher-32 checksum.
class Writer {
public:
  explicit Writer(hid_t file) : file_(file) {}
  template <typename T> void value(const std::string& name, const T& v) { write(name, &v, 1); }
  template <typename T> void vector(const std::string& name, const std::vector<T>& v) {
    write(name, v.data(), v.size());
  }
  void string(const std::string& name, const std::string& s) { write(name, s.data(), s.size()); }
  bool ok() const { return ok_; }

private:
  template <typename T> void write(const std::string& name, const T* data, std::size_t count) {
    static_assert(std::is_trivially_copyable_v<T>);
    const hsize_t n = elements<T>(count), unlimited = H5S_UNLIMITED;
    const hsize_t chunk = std::clamp<hsize_t>(n, 1, 1 << 16);
    const hid_t space = H5Screate_simple(1, &n, &unlimited);
    const hid_t properties = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(properties, 1, &chunk);
    H5Pset_fletcher32(properties);
    const hid_t links = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(links, 1); // "particles/x" creates the group
    const hid_t set =
        H5Dcreate2(file_, name.c_str(), element_type<T>(), space, links, properties, H5P_DEFAULT);
    H5Pclose(links);
    ok_ = ok_ && set >= 0 &&
          (n == 0 || H5Dwrite(set, element_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0);
    if (set >= 0)
      H5Dclose(set);
    H5Pclose(properties);
    H5Sclose(space);
  }
  hid_t file_;
  bool ok_ = true;
};

// Reads what Writer wrote; a missing dataset, a wrong size or a failed checksum is an error.
class Reader {
public:
  Reader(hid_t file, std::string path) : file_(file), path_(std::move(path)) {}
  template <typename T> void value(const std::string& name, T& v) {
    bool single = false;
    read(name, [&](std::size_t n) {
      single = n == 1;
      return single ? &v : nullptr;
    });
    if (!single)
      fail(name);
  }
  template <typename T> void vector(const std::string& name, std::vector<T>& v) {
    read(name, [&](std::size_t n) {
      v.resize(n);
      return v.data();
    });
  }
  void string(const std::string& name, std::string& s) {
    read(name, [&](std::size_t n) {
      s.resize(n);
      return s.data();
    });
  }

private:
  // `storage(count)` sizes the destination for count elements of T and returns it (nullptr:
  // the destination cannot hold count elements).
  template <typename Storage> void read(const std::string& name, Storage storage) {
    using T = std::remove_pointer_t<decltype(storage(0))>;
    const hid_t set = H5Dopen2(file_, name.c_str(), H5P_DEFAULT);
    if (set < 0)
      fail(name);
    const hid_t space = H5Dget_space(set);
    hsize_t n = 0;
    H5Sget_simple_extent_dims(space, &n, nullptr);
    H5Sclose(space);
    const std::size_t per_element = elements<T>(1);
    const bool whole = n % per_element == 0; // a whole number of elements of T
    const std::size_t count = whole ? n / per_element : 0;
    T* data = whole ? storage(count) : nullptr;
    const bool ok = whole && (count == 0 || (data && H5Dread(set, element_type<T>(), H5S_ALL,
                                                             H5S_ALL, H5P_DEFAULT, data) >= 0));
    H5Dclose(set);
    if (!ok)
      fail(name);
  }
  [[noreturn]] void fail(const std::string& name) const {
    throw InputError("--resume: " + path_ + " is corrupt or truncated (dataset '" + name +
                     "' is missing or fails its checksum)");
  }
  hid_t file_;
  std::string path_;
};

// The particle arrays, member by member (state and per-step values alike).
#define MAGCHAIN_PARTICLE_MEMBERS(X)                                                               \
  X(x)                                                                                             \
  X(y)                                                                                             \
  X(vx)                                                                                            \
  X(vy)                                                                                            \
  X(rho) X(mass) X(volume) X(inverse_viscous_moment) X(density) X(velocity_x) X(velocity_y)        \
      X(pressure) X(viscous_vx) X(viscous_vy) X(ax) X(ay) X(drho_dt)                               \
          X(inverse_viscous_moment_next) X(current_volume) X(force_x) X(force_y) X(continuity_sum) \
              X(moment_sum) X(lever_torque) X(shift_vx) X(shift_vy) X(transport_ax)                \
                  X(transport_ay) X(kind) X(body) X(id)
template <typename Archive, typename Particles> void particle_arrays(Archive& a, Particles& p) {
#define MAGCHAIN_ARCHIVE_MEMBER(member) a.vector("particles/" #member, p.member);
  MAGCHAIN_PARTICLE_MEMBERS(MAGCHAIN_ARCHIVE_MEMBER)
#undef MAGCHAIN_ARCHIVE_MEMBER
}

template <typename Archive, typename C> void contents(Archive& a, C& c) {
  a.string("scene/name", c.scene_name);
  a.string("scene/text", c.scene_text);
  std::uint64_t overrides = c.overrides.size();
  a.value("scene/override_count", overrides);
  if constexpr (std::is_same_v<Archive, Reader>)
    c.overrides.resize(overrides);
  for (std::size_t k = 0; k < c.overrides.size(); ++k)
    a.string("scene/override_" + std::to_string(k), c.overrides[k]);
  a.value("run/elapsed_wall_time_s", c.elapsed_wall_time_s);
  a.value("loop/step", c.loop.step);
  a.value("loop/sub_steps", c.loop.sub_steps);
  a.value("loop/step_division", c.loop.step_division);
  a.value("loop/largest_step_division", c.loop.largest_step_division);
  auto& stress = c.loop.stress;
  a.vector("loop/stress/time", stress.time);
  a.vector("loop/stress/strain", stress.strain);
  a.vector("loop/stress/strain_rate", stress.strain_rate);
  a.vector("loop/stress/sigma_bottom", stress.sigma_bottom);
  a.vector("loop/stress/sigma_top", stress.sigma_top);
  a.vector("loop/stress/mean_stress", stress.mean_stress);
  a.value("loop/bin/time", c.loop.bin.time);
  a.value("loop/bin/bottom", c.loop.bin.bottom);
  a.value("loop/bin/top", c.loop.bin.top);
  a.value("loop/bin/count", c.loop.bin.count);
  a.value("loop/smallest_gap", c.loop.smallest_gap);
  particle_arrays(a, c.particles);
  a.value("solver/first_step", c.solver_first_step);
  a.value("solver/last_dt", c.solver_last_dt);
  a.vector("solver/projection_pressure", c.projection_pressure);
  a.vector("solver/projection_increment", c.projection_increment);
  a.vector("cylinders/state", c.cylinders);
  a.value("cylinders/started", c.cylinders_started);
  a.value("cylinders/last_dt", c.cylinders_last_dt);
  a.vector("magnetic/solved_at", c.magnetic.solved_at);
  a.vector("magnetic/loads", c.magnetic.loads);
  a.value("magnetic/solves", c.magnetic.solves);
  a.value("magnetic/requests", c.magnetic.requests);
  a.value("magnetic/mesh_regenerations", c.magnetic.mesh_regenerations);
  a.value("magnetic/amg_rebuilds", c.magnetic.amg_rebuilds);
  a.value("magnetic/solve_time", c.magnetic.solve_time);
  a.value("magnetic/error_indicator", c.magnetic.error_indicator);
  a.string("magnetic/method", c.magnetic.method);
  a.vector("magnetic/mesh_origin", c.magnetic.mesh_origin);
  a.vector("outputs/snapshot_times", c.outputs.snapshot_times);
  a.vector("outputs/snapshot_sizes", c.outputs.snapshot_sizes);
  a.value("outputs/stress_csv_bytes", c.outputs.stress_csv_bytes);
  a.value("outputs/cylinders_csv_bytes", c.outputs.cylinders_csv_bytes);
  a.value("outputs/chain_csv_bytes", c.outputs.chain_csv_bytes);
  a.value("outputs/magnetic_solves_csv_bytes", c.outputs.magnetic_solves_csv_bytes);
}

// HDF5 prints its error stack on failures; a corrupt checkpoint is reported by Reader.
class QuietHdf5Errors {
public:
  QuietHdf5Errors() {
    H5Eget_auto2(H5E_DEFAULT, &function_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, function_, data_); }

private:
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
};

} // namespace

std::string checkpoint_path(const std::string& directory) {
  return directory + "/checkpoint.h5";
}

void write_checkpoint(const std::string& directory, const Checkpoint& checkpoint) {
  const std::string path = checkpoint_path(directory), partial = path + ".partial";
  QuietHdf5Errors quiet;
  // the latest file format: its metadata carries checksums too
  const hid_t access = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(access, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
  const hid_t file = H5Fcreate(partial.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access);
  H5Pclose(access);
  if (file < 0)
    throw std::runtime_error("cannot write " + partial);
  Writer writer(file);
  writer.value("format_version", format_version);
  contents(writer, checkpoint);
  const bool closed = H5Fclose(file) >= 0;
  if (!writer.ok() || !closed)
    throw std::runtime_error("writing " + partial + " failed");
  if (std::rename(partial.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + partial + " to " + path);
}

Checkpoint read_checkpoint(const std::string& directory) {
  const std::string path = checkpoint_path(directory);
  if (!std::filesystem::exists(path))
    throw InputError("--resume: no checkpoint at " + path);
  QuietHdf5Errors quiet;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0)
    throw InputError("--resume: " + path + " is not a magchain checkpoint (HDF5)");
  Checkpoint checkpoint;
  try {
    Reader reader(file, path);
    int version = 0;
    reader.value("format_version", version);
    if (version != format_version)
      throw InputError("--resume: " + path + " has checkpoint format " + std::to_string(version) +
                       "; this magchain reads format " + std::to_string(format_version));
    contents(reader, checkpoint);
  } catch (...) {
    H5Fclose(file);
    throw;
  }
  H5Fclose(file);
  return checkpoint;
}

} // namespace magchain
