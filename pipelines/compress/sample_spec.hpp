#pragma once
/// \file The graded, shape-mixed sample every test of gangue uses (`gangue compress`, `gangue
/// repose`): the materials and DEM settings, `sample.*`, `grading.*` and `shapes.*`, and the
/// filling of a container under gravity (`deposition.*`). One reader and one set of rules for
/// them (docs/compress.md, "Keys"); each test reads its own container and procedure beside.

#include <filesystem>
#include <stdexcept>
#include <string>

#include "dem/system.hpp"
#include "pipelines/common/config.hpp"
#include "pipelines/compress/particle_factory.hpp"

namespace pipelines {

/// The sample and what it is simulated with.
struct SampleSpec {
  FactorySpec factory;
  std::string particle_material_name = "gangue";  ///< sample.material
  dem::Settings settings;
  dem::MaterialTable materials;
  int particle_material = 0;
};

/// Filling and deposition under gravity.
struct DepositionSpec {
  /// Height of the (virtual, taller) fill cylinder the particles are placed in [m];
  /// 0 = automatic (max(container height, 4 x solid height)).
  double fill_height = 0;
  double initial_speed = 0.5;    ///< downward speed given to every particle at placement [m/s]
  double settle_speed = 0.005;   ///< deposition ends when the rms speed falls below [m/s]
  double check_interval = 1e-3;  ///< simulated time between kinetic-energy checks [s]
  double min_time = 0.02;        ///< never stop before [s]
  double max_time = 1.0;         ///< give up (error) after [s]
};

/// A value of a spec that breaks a rule; `key` is its configuration key (docs/compress.md,
/// docs/repose.md), what() reads "key: message".
class SpecError : public std::invalid_argument {
 public:
  SpecError(std::string key, std::string message)
      : std::invalid_argument(key + ": " + message),
        key(std::move(key)),
        message(std::move(message)) {}
  std::string key, message;
};

/// Throws SpecError for `key` unless `ok`.
void require(bool ok, const std::string& key, const std::string& message);

/// The rules of sample.*, grading.* and shapes.*. \throws SpecError naming the key.
void validate(const SampleSpec& s);
/// The rules of deposition.*. \throws SpecError naming the key.
void validate(const DepositionSpec& d);
/// The longest particle that can be drawn (D times the largest L/I of a template) must be
/// shorter than the container's inner `diameter` [m], whose key is `key`.
/// \throws SpecError naming `key`.
void validate_fit(const FactorySpec& f, double diameter, const std::string& key);

/// Where filled factory templates are kept between runs unless `shapes.cache` says: the
/// folder "templates" under $GANGUE_CACHE_DIR, else $XDG_CACHE_HOME/gangue, else
/// ~/.cache/gangue; empty when none is set.
std::filesystem::path default_template_cache();

/// Reads [materials], [[interactions]], [simulation], sample.*, grading.* and shapes.* (a key
/// left out keeps the struct's default) and validates them; other keys are left to the
/// caller (who calls cfg.check_unused()). \throws ConfigError naming the file, key and value.
SampleSpec read_sample_spec(const Config& cfg);
/// Reads deposition.* (not validated: the caller validates with the whole spec).
DepositionSpec read_deposition_spec(const Config& cfg);

/// Turns a SpecError of a spec read from `cfg` into a ConfigError naming the key the value
/// came from (the shape ratio from shapes.library or shapes.templates, the largest size from
/// the last of grading.sieves). \throws ConfigError always.
[[noreturn]] void fail_spec(const Config& cfg, const SpecError& e);

}  // namespace pipelines
