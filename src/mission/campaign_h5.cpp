#include "mission/campaign_h5.h"

#ifdef RVDSIM_HAVE_HDF5
#include <hdf5.h>
#endif

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/line_file.h"
#include "mission/campaign_runner.h"

namespace rvd {

namespace fs = std::filesystem;

#ifdef RVDSIM_HAVE_HDF5
namespace {

// campaign.h5 is built in memory (HDF5's core driver, no backing store) and
// written by write_file_atomically: HDF5 itself never writes to the disk, so
// a full disk is one checked write (IoError) instead of a half-flushed file
// that HDF5's own clean-up at exit then crashes on. Every call is checked;
// HDF5's error-stack printing is off, the message says what failed. Every
// object is without its creation time, so the same runs give the same bytes.
class H5Writer {
 public:
  explicit H5Writer(const std::string& name) : name_(name) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    fcpl_ = check(H5Pcreate(H5P_FILE_CREATE), "H5Pcreate");
    fapl_ = check(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate");
    gcpl_ = check(H5Pcreate(H5P_GROUP_CREATE), "H5Pcreate");
    dcpl_ = check(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate");
    check(H5Pset_obj_track_times(fcpl_, 0), "H5Pset_obj_track_times");
    check(H5Pset_obj_track_times(gcpl_, 0), "H5Pset_obj_track_times");
    check(H5Pset_obj_track_times(dcpl_, 0), "H5Pset_obj_track_times");
    check(H5Pset_fapl_core(fapl_, 1 << 20, 0), "H5Pset_fapl_core");
    file_ = check(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, fcpl_, fapl_), "H5Fcreate");
  }
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;
  ~H5Writer() {
    if (file_ >= 0) H5Fclose(file_);
    for (hid_t p : {dcpl_, gcpl_, fapl_, fcpl_}) {
      if (p >= 0) H5Pclose(p);
    }
  }
  hid_t group(hid_t parent, const std::string& name) {
    return check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, gcpl_, H5P_DEFAULT),
                 "create group " + name);
  }
  void close_group(hid_t g) { check(H5Gclose(g), "close a group"); }
  void data(hid_t parent, const std::string& name, hid_t type, const void* values,
            std::initializer_list<hsize_t> shape) {
    const std::vector<hsize_t> dims(shape);
    const hid_t space =
        check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), "H5Screate");
    const hid_t d = H5Dcreate2(parent, name.c_str(), type, space, H5P_DEFAULT, dcpl_, H5P_DEFAULT);
    herr_t written = 0;
    if (d >= 0 && dims[0] > 0) written = H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values);
    const herr_t closed = d >= 0 ? H5Dclose(d) : 0;
    H5Sclose(space);
    check(d, "create dataset " + name);
    check(written, "write dataset " + name);
    check(closed, "close dataset " + name);
  }
  void text(hid_t parent, const std::string& name, const std::string& value) {
    const hid_t type = check(H5Tcopy(H5T_C_S1), "H5Tcopy");
    H5Tset_size(type, value.size() + 1);
    attribute(parent, name, type, value.c_str());
    H5Tclose(type);
  }
  void number(hid_t parent, const std::string& name, std::int64_t value) {
    attribute(parent, name, H5T_NATIVE_INT64, &value);
  }
  hid_t file() const { return file_; }
  // The whole file as bytes, after flushing HDF5's caches into the image.
  std::string image() {
    check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "H5Fflush");
    const ssize_t size = H5Fget_file_image(file_, nullptr, 0);
    check(size, "H5Fget_file_image");
    std::string bytes(static_cast<std::size_t>(size), '\0');
    check(H5Fget_file_image(file_, bytes.data(), bytes.size()), "H5Fget_file_image");
    return bytes;
  }

 private:
  template <class Id>
  Id check(Id id, const std::string& what) const {
    if (id < 0) throw RuntimeError(name_ + ": HDF5 could not " + what);
    return id;
  }
  void attribute(hid_t parent, const std::string& name, hid_t type, const void* value) {
    const hid_t space = check(H5Screate(H5S_SCALAR), "H5Screate");
    const hid_t a = H5Acreate2(parent, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
    const herr_t written = a >= 0 ? H5Awrite(a, type, value) : 0;
    const herr_t closed = a >= 0 ? H5Aclose(a) : 0;
    H5Sclose(space);
    check(a, "create attribute " + name);
    check(written, "write attribute " + name);
    check(closed, "close attribute " + name);
  }

  std::string name_;
  hid_t fcpl_ = -1, fapl_ = -1, gcpl_ = -1, dcpl_ = -1, file_ = -1;
};

}  // namespace

void write_campaign_h5(const Campaign& c, const fs::path& output_dir,
                       const nlohmann::ordered_json& runs) {
  const fs::path final_file = output_dir / "campaign.h5";
  H5Writer h(final_file.string());
  h.text(h.file(), "campaign", c.name);
  h.text(h.file(), "scenario", c.scenario_file);
  h.number(h.file(), "campaign_seed", static_cast<std::int64_t>(c.seed));
  h.number(h.file(), "runs_planned", c.runs);
  std::vector<std::int64_t> index;
  std::vector<std::uint64_t> seed;
  std::vector<std::int8_t> docked;
  std::vector<double> propellant;
  for (const auto& r : runs) {
    index.push_back(r["run"].get<std::int64_t>());
    seed.push_back(r["seed"].get<std::uint64_t>());
    docked.push_back(r["docked"].get<bool>() ? 1 : 0);
    propellant.push_back(r.contains("propellant_kg") ? r["propellant_kg"].get<double>() : NAN);
  }
  const hsize_t n = index.size();
  const hid_t g = h.group(h.file(), "runs");
  h.data(g, "run", H5T_NATIVE_INT64, index.data(), {n});
  h.data(g, "seed", H5T_NATIVE_UINT64, seed.data(), {n});
  h.data(g, "docked", H5T_NATIVE_INT8, docked.data(), {n});
  h.data(g, "propellant_kg", H5T_NATIVE_DOUBLE, propellant.data(), {n});
  h.close_group(g);
  const hid_t t = h.group(h.file(), "trajectories");
  for (std::int64_t i : index) {
    std::ifstream in(output_dir / "runs" / run_folder_name(i) / "trajectory.csv");
    if (!in) continue;
    std::string line;
    std::getline(in, line);  // header
    std::vector<double> time, r, v, p;
    while (std::getline(in, line)) {
      double x[8];
      if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &x[0], &x[1], &x[2], &x[3],
                      &x[4], &x[5], &x[6], &x[7]) != 8) {
        throw RuntimeError("runs/" + run_folder_name(i) + "/trajectory.csv: bad line");
      }
      time.push_back(x[0]);
      r.insert(r.end(), {x[1], x[2], x[3]});
      v.insert(v.end(), {x[4], x[5], x[6]});
      p.push_back(x[7]);
    }
    const hsize_t m = time.size();
    const hid_t run = h.group(t, run_folder_name(i));
    h.data(run, "time_s", H5T_NATIVE_DOUBLE, time.data(), {m});
    h.data(run, "r_CT_H_m", H5T_NATIVE_DOUBLE, r.data(), {m, 3});
    h.data(run, "v_CT_H_mps", H5T_NATIVE_DOUBLE, v.data(), {m, 3});
    h.data(run, "propellant_kg", H5T_NATIVE_DOUBLE, p.data(), {m});
    h.close_group(run);
  }
  h.close_group(t);
  write_file_atomically(final_file, h.image());
}
#else
void write_campaign_h5(const Campaign&, const fs::path&, const nlohmann::ordered_json&) {}
#endif

}  // namespace rvd
