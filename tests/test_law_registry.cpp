// The law registry (laws/law_registry.hpp) and the records built on it (laws/law_record.hpp):
// every registered law is its own name, round-trips bit for bit through its record, names its
// fields when a record is refused, and the fclib file stored before the registry existed
// (tests/fuzz/corpus/fclib/laws-2d.hdf5) reloads and is written again with the same laws group.

#include "hdf5_dataset.hpp"
#include "laws/cohesive_zone_law.hpp"
#include "laws/law_record.hpp"
#include "laws/law_registry.hpp"
#include "problems/files/fclib_file.hpp"
#include "scratch_directory.hpp"

#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

using namespace delassus;

namespace {

// A record each law with fields accepts, and the μ its contacts have. Values such as 1/3 are
// not short decimals, so a record that went through text or float would not come back equal.
struct SampleRecord {
  std::vector<double> values;
  double mu;
};

const std::map<std::string, SampleRecord>& sample_records() {
  static const std::map<std::string, SampleRecord> samples = {
      {"cohesive_contact_2d", {{1.0 / 3.0, 0.05, 0.2, 1e-4 / 3.0}, 0.2}},
      {"cohesive_zone_2d",
       {{1.0 / 3.0, 2.0 / 7.0, 1e-2, 0.125, 0.2, 1e-3, 0.123456789012345, 187.5, 1.0 / 11.0,
         -3.0 / 13.0, 0.7e-4, 1e-4},
        0.2}},
  };
  return samples;
}

// The sample record of `registration`; a law without fields needs none.
SampleRecord sample_record(const LawRegistration& registration) {
  if (registration.fields.empty()) return {{}, 0.3};
  const auto found = sample_records().find(std::string(registration.name));
  INFO("law " << registration.name << " has fields: give it a sample record in this file");
  REQUIRE(found != sample_records().end());
  REQUIRE(found->second.values.size() == registration.fields.size());
  return found->second;
}

std::vector<std::uint64_t> bits(const std::vector<double>& values) {
  std::vector<std::uint64_t> out;
  for (const double value : values) out.push_back(std::bit_cast<std::uint64_t>(value));
  return out;
}

// Everything a strategy can ask of a law, at one point (r, u), as one vector of numbers.
std::vector<double> law_outputs(const InteractionLaw& law, const std::vector<double>& r,
                                const std::vector<double>& u, const std::vector<double>& w,
                                double mu) {
  const int d = law.dimension();
  const std::vector<double> rho(static_cast<std::size_t>(d), 0.7);
  std::vector<double> residual(d), phi(d), a(d * d), b(d * d), fb(d), fa(d * d), fbb(d * d);
  law.natural_map_residual(r.data(), u.data(), mu, residual.data());
  law.alart_curnier(r.data(), u.data(), mu, rho.data(), phi.data(), a.data(), b.data());
  law.fischer_burmeister(r.data(), u.data(), mu, fb.data(), fa.data(), fbb.data());
  std::vector<double> impulse = r;
  const LocalSolveResult local = law.solve_local(w.data(), u.data(), mu, impulse.data());
  std::vector<double> out;
  for (const auto* part : {&residual, &phi, &a, &b, &fb, &fa, &fbb, &impulse})
    out.insert(out.end(), part->begin(), part->end());
  out.push_back(local.converged ? 1.0 : 0.0);
  out.push_back(static_cast<double>(local.status));
  out.push_back(local.iterations);
  if (const std::optional<LcpForm> form = law.lcp_form(mu)) {
    for (const Eigen::MatrixXd* m :
         {&form->impulse_from_unknowns, &form->slack_from_velocity, &form->slack_from_unknowns})
      out.insert(out.end(), m->data(), m->data() + m->size());
    out.insert(out.end(), form->impulse_offset.data(),
               form->impulse_offset.data() + form->impulse_offset.size());
    out.insert(out.end(), form->slack_offset.data(),
               form->slack_offset.data() + form->slack_offset.size());
  }
  return out;
}

// A law no registration knows, and one that takes a registered law's name without its type.
class UnregisteredLaw final : public InteractionLaw {
 public:
  explicit UnregisteredLaw(std::string_view name) : InteractionLaw(2), name_(name) {}
  std::string_view name() const override { return name_; }

 protected:
  LocalSolveResult do_solve_local(const double*, const double*, double, double*) const override {
    return {};
  }
  void do_natural_map_residual(const double*, const double*, double, double*) const override {}
  void do_alart_curnier(const double*, const double*, double, const double*, double*, double*,
                        double*) const override {}
  void do_fischer_burmeister(const double*, const double*, double, double*, double*,
                             double*) const override {}

 private:
  std::string_view name_;
};

std::string read_string_dataset(const std::string& path, const std::string& name) {
  Hdf5ErrorSilence silence;
  const Hdf5Handle file = hdf5_file_handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  REQUIRE(file);
  const Hdf5Handle dataset = hdf5_dataset_handle(H5Dopen2(file.get(), name.c_str(), H5P_DEFAULT));
  REQUIRE(dataset);
  const Hdf5Handle type = hdf5_datatype_handle(H5Dget_type(dataset.get()));
  REQUIRE(H5Tis_variable_str(type.get()) == 0);
  std::string text(H5Tget_size(type.get()), '\0');
  REQUIRE(H5Dread(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()) >= 0);
  return text;
}

}  // namespace

TEST_CASE("registered laws have unique names, each its law's name()", "[laws][registry]") {
  std::set<std::string_view> names;
  for (const LawRegistration& registration : registered_laws()) {
    CAPTURE(registration.name);
    CHECK(names.insert(registration.name).second);
    CHECK(registration.create(sample_record(registration).values)->name() == registration.name);
    CHECK(recorded_value_count(registration.name) == registration.fields.size());
    std::set<std::string_view> fields(registration.fields.begin(), registration.fields.end());
    CHECK(fields.size() == registration.fields.size());
  }
  CHECK(names.size() == recorded_law_names().size());
  // Written files list the names in this order: the first four must stay where they are.
  REQUIRE(recorded_law_names().size() >= 4);
  CHECK(std::vector<std::string_view>(recorded_law_names().begin(),
                                      recorded_law_names().begin() + 4) ==
        std::vector<std::string_view>{"signorini_coulomb_2d", "signorini_coulomb_3d",
                                      "cohesive_contact_2d", "cohesive_zone_2d"});
}

TEST_CASE("every registered law round-trips bit for bit through its record", "[laws][registry]") {
  std::mt19937 generator(45);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (const LawRegistration& registration : registered_laws()) {
    CAPTURE(registration.name);
    const SampleRecord sample = sample_record(registration);
    const auto law = law_from_record(registration.name, sample.values);
    const LawRecord record = law_record(*law);
    CHECK(record.name == registration.name);
    CHECK(bits(record.values) == bits(sample.values));
    const auto rebuilt = law_from_record(record.name, record.values);
    CHECK(rebuilt->dimension() == law->dimension());
    const auto d = static_cast<std::size_t>(law->dimension());
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> r(d), u(d), f(d * d), w(d * d, 0.0);
      for (double& x : r) x = uniform(generator);
      for (double& x : u) x = uniform(generator);
      for (double& x : f) x = uniform(generator);
      for (std::size_t i = 0; i < d; ++i)  // W = F Fᵀ + I/10, symmetric positive definite
        for (std::size_t j = 0; j < d; ++j) {
          for (std::size_t k = 0; k < d; ++k) w[i * d + j] += f[i * d + k] * f[j * d + k];
          if (i == j) w[i * d + j] += 0.1;
        }
      CHECK(bits(law_outputs(*rebuilt, r, u, w, sample.mu)) ==
            bits(law_outputs(*law, r, u, w, sample.mu)));
    }
  }
}

TEST_CASE("an unknown law is refused with every known law listed", "[laws][registry]") {
  const UnregisteredLaw glue("magic_glue");
  for (const std::string_view name : recorded_law_names()) {
    CAPTURE(name);
    CHECK_THROWS_WITH(law_from_record("magic_glue", {}),
                      Catch::StartsWith("law 'magic_glue' is not known; known laws: ") &&
                          Catch::Contains(std::string(name)));
    CHECK_THROWS_WITH(recorded_value_count("magic_glue"), Catch::Contains(std::string(name)));
    CHECK_THROWS_WITH(law_record(glue),
                      Catch::StartsWith("law 'magic_glue' cannot be recorded: it is not "
                                        "registered; known laws: ") &&
                          Catch::Contains(std::string(name)));
  }
  // A law that takes a registered name is recorded only if it is that law.
  const UnregisteredLaw impostor("cohesive_zone_2d");
  CHECK_THROWS_WITH(law_record(impostor),
                    "law 'cohesive_zone_2d' cannot be recorded: it is not the registered type of "
                    "that name");
}

TEST_CASE("a record of the wrong length is refused naming the law and its fields",
          "[laws][registry]") {
  for (const LawRegistration& registration : registered_laws()) {
    CAPTURE(registration.name);
    std::vector<double> values = sample_record(registration).values;
    values.push_back(1.0);
    const std::string count = "law '" + std::string(registration.name) + "' has " +
                              std::to_string(values.size()) + " values; it must have " +
                              std::to_string(registration.fields.size()) + " (fields: ";
    CHECK_THROWS_WITH(law_from_record(registration.name, values), Catch::StartsWith(count));
    for (const std::string_view field : registration.fields)
      CHECK_THROWS_WITH(law_from_record(registration.name, values),
                        Catch::Contains(std::string(field)));
    if (registration.fields.empty())
      CHECK_THROWS_WITH(law_from_record(registration.name, values), Catch::EndsWith("none)"));
  }
}

TEST_CASE("a refused value is named by its law and its field", "[laws][registry]") {
  // Every field of a record is a finite number: NaN in field k must be refused as field k, so a
  // factory that put a value in another field, or a field named other than the law's check
  // names it, fails here.
  for (const LawRegistration& registration : registered_laws()) {
    const SampleRecord sample = sample_record(registration);
    for (std::size_t k = 0; k < registration.fields.size(); ++k) {
      CAPTURE(registration.name, registration.fields[k]);
      std::vector<double> values = sample.values;
      values[k] = std::numeric_limits<double>::quiet_NaN();
      CHECK_THROWS_WITH(law_from_record(registration.name, values),
                        Catch::StartsWith("law '" + std::string(registration.name) +
                                          "': " + std::string(registration.fields[k]) + " = "));
    }
  }
  // And a value out of range, not only NaN.
  std::vector<double> bond = sample_records().at("cohesive_zone_2d").values;
  bond[7] = -1.0;  // area
  CHECK_THROWS_WITH(law_from_record("cohesive_zone_2d", bond),
                    Catch::StartsWith("law 'cohesive_zone_2d': area = -1") &&
                        Catch::Contains("must be finite and > 0 (m^2)"));
}

TEST_CASE("the fclib file stored before the registry reloads and is written the same",
          "[laws][registry][fclib]") {
  const std::string stored =
      std::string(DELASSUS_SOURCE_DIR) + "/tests/fuzz/corpus/fclib/laws-2d.hdf5";
  const ContactProblem problem = read_fclib_problem(stored);
  REQUIRE(problem.contacts() == 2);
  CHECK(problem.law(0).name() == "cohesive_zone_2d");
  CHECK(problem.law(1).name() == "cohesive_contact_2d");
  const auto& bond = dynamic_cast<const CohesiveZoneLaw2D&>(problem.law(0));
  CHECK(bond.step().adhesion == 0.5);
  CHECK(bond.step().predicted_jump(1) == -2e-4);
  CHECK(law_record(problem.law(1)).values == std::vector<double>{1e4, 0.05, 0.0, 1e-4});

  testing::TemporaryDirectory directory;
  const std::string written = directory.file("laws-2d.hdf5");
  write_fclib_problem(written, problem);
  // The names of the stored file come first, in their order; a law registered since then may
  // follow them (its name is then listed too, and indices into the list are unchanged).
  std::string stored_names = read_string_dataset(stored, "/delassus_laws/law_names");
  stored_names.pop_back();  // the terminating NUL
  CHECK(stored_names ==
        "signorini_coulomb_2d signorini_coulomb_3d cohesive_contact_2d "
        "cohesive_zone_2d");
  CHECK_THAT(read_string_dataset(written, "/delassus_laws/law_names"),
             Catch::StartsWith(stored_names));
  for (const char* integers : {"/delassus_laws/format_version", "/delassus_laws/count",
                               "/delassus_laws/kind", "/delassus_laws/law_index"}) {
    CAPTURE(integers);
    CHECK(testing::read_dataset<int>(written, integers) ==
          testing::read_dataset<int>(stored, integers));
  }
  CHECK(bits(testing::read_dataset<double>(written, "/delassus_laws/values")) ==
        bits(testing::read_dataset<double>(stored, "/delassus_laws/values")));
}
