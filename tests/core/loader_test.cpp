// The plugin loader refuses every kind of broken module with one message naming the file.
#include "gaitlab/plugin/loader.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "gaitlab/plugin/gait.hpp"
#include "gaitlab/plugin/schema.hpp"

namespace gaitlab {
namespace {

std::string fixture(const std::string& folder, const std::string& name) {
  return std::string(GAITLAB_FIXTURE_DIR) + "/" + folder + "/gaitlab-gait-" + name + ".so";
}

// Opening `path` must fail with a message that starts with the path and contains `reason`.
void expect_refused(const std::string& path, const std::string& reason) {
  try {
    PluginModule::open(path);
    ADD_FAILURE() << path << " was accepted";
  } catch (const PluginLoadError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(reason), std::string::npos) << message;
  }
}

TEST(Loader, OpensAGoodModuleAndCreatesItsPlugin) {
  auto module = PluginModule::open(fixture("good", "good"));
  EXPECT_EQ(module->type_name(), "gait.fixture");
  EXPECT_EQ(module->kind(), PluginKind::Gait);
  Diagnostics d;
  const Params params =
      validate_params(schema_of(module->descriptor()), YAML::Load("{cycle_time: 2.0}"),
                      {"test.yaml", "gait.params", ""}, d);
  ASSERT_TRUE(d.empty()) << d.str();
  auto gait = create_plugin<Gait>(module, params);
  EXPECT_DOUBLE_EQ(gait->cycle_time(), 2.0);
}

// gaitlab::kNoParams is the plain form of a plugin without parameters.
TEST(Loader, APluginWithoutParametersDeclaresTheEmptySchema) {
  const auto module = PluginModule::open(fixture("noparams", "noparams"));
  EXPECT_EQ(module->descriptor().param_count, 0u);
  EXPECT_NE(create_plugin<Gait>(module, Params{}), nullptr);
}

// A plugin defined at run time (what a Python class becomes): checked as a descriptor is,
// its closures called for create, destroy and channels, its origin its path.
class ConstantGait : public Gait {
 public:
  explicit ConstantGait(double cycle) : cycle_(cycle) {}
  void prepare(const RobotModel&) override {}
  double cycle_time() const override { return cycle_; }
  double duty_factor() const override { return 0.5; }
  StepShape step_shape() const override { return {}; }
  bool statically_stable() const override { return false; }
  void phases(double, OptionalRef<const RobotState>, std::span<LegPhase>) override {}

 private:
  double cycle_;
};

PluginDefinition constant_gait(int& alive) {
  PluginDefinition def;
  def.origin = "/somewhere/gaits.py";
  def.kind = PluginKind::Gait;
  def.type_name = "python:gaits.Constant";
  def.version = "0.1.0";
  def.summary = "a constant gait";
  def.params.push_back({"cycle_time", ParamType::Real, "1.5", 0.1, 10.0, "s", "the cycle", ""});
  def.create = [&alive](const Params& p) -> void* {
    ++alive;
    return static_cast<Gait*>(new ConstantGait(p.real("cycle_time")));
  };
  def.destroy = [&alive](void* object) {
    --alive;
    delete static_cast<Gait*>(object);
  };
  return def;
}

TEST(Loader, ADefinedPluginIsMadeAndDestroyedByItsClosures) {
  int alive = 0;
  const auto module = PluginModule::define(constant_gait(alive));
  EXPECT_EQ(module->path(), "/somewhere/gaits.py");
  EXPECT_EQ(module->type_name(), "python:gaits.Constant");
  Diagnostics d;
  const Params params = validate_params(schema_of(module->descriptor()), YAML::Load("{}"),
                                        {"test.yaml", "gait.params", ""}, d);
  ASSERT_TRUE(d.empty()) << d.str();
  {
    auto gait = create_plugin<Gait>(module, params);
    EXPECT_EQ(alive, 1);
    EXPECT_DOUBLE_EQ(gait->cycle_time(), 1.5);
  }
  EXPECT_EQ(alive, 0);
}

TEST(Loader, RefusesABrokenDefinitionNamingItsOrigin) {
  int alive = 0;
  PluginDefinition bad_default = constant_gait(alive);
  bad_default.params[0].default_value = "20";
  PluginDefinition no_channels = constant_gait(alive);
  no_channels.kind = PluginKind::Analyser;
  PluginDefinition no_mode = constant_gait(alive);
  no_mode.kind = PluginKind::Controller;
  const std::pair<PluginDefinition*, std::string> cases[] = {
      {&bad_default, "parameter 'cycle_time' has an invalid default: 20 is above the maximum 10"},
      {&no_channels, "an analyser must declare its channels"},
      {&no_mode, "a controller's descriptor must state its command mode"}};
  for (const auto& [def, reason] : cases) {
    try {
      PluginModule::define(*def);
      ADD_FAILURE() << reason << ": accepted";
    } catch (const PluginLoadError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind("/somewhere/gaits.py: python:gaits.Constant: ", 0), 0u) << message;
      EXPECT_NE(message.find(reason), std::string::npos) << message;
    }
  }
}

TEST(Loader, RefusesAMissingFile) {
  expect_refused("/nonexistent/gaitlab-gait-x.so", "file not found");
}

TEST(Loader, RefusesAModuleWithoutEntryPoint) {
  expect_refused(fixture("noentry", "noentry"), "no entry point gaitlab_plugin_descriptor()");
}

TEST(Loader, RefusesWrongMagic) {
  expect_refused(fixture("badmagic", "badmagic"), "wrong magic number");
}

TEST(Loader, RefusesAnotherAbiVersion) {
  expect_refused(fixture("badabi", "badabi"), "built for plugin ABI version 999");
}

TEST(Loader, RefusesAWrongDescriptorSize) {
  expect_refused(fixture("badsize", "badsize"), "descriptor size 16 bytes");
}

TEST(Loader, RefusesAnotherStandardLibraryOrEigenLayout) {
  // Both tags in the message: the user sees which side differs.
  expect_refused(fixture("badbuild", "badbuild"),
                 std::string("built with libstdc++ 11 cxx11-abi 1, Eigen 3.3.9 align 32/32, this "
                             "gaitlab with ") +
                     gaitlab::kBuildAbi);
}

TEST(Loader, RefusesDescriptorDataOfAnotherKind) {
  expect_refused(fixture("badmode", "badmode"),
                 "descriptor states a command mode, but only a controller has one");
}

TEST(Loader, RefusesATypeNameOfAnotherKind) {
  expect_refused(fixture("badprefix", "badprefix"), "must start with 'gait.'");
}

TEST(Loader, RefusesAnInvalidDefault) {
  expect_refused(fixture("baddefault", "baddefault"), "parameter 'ratio' has an invalid default");
}

TEST(Loader, RefusesAnUnresolvedSymbol) {
  expect_refused(fixture("unresolved", "unresolved"), "unresolved symbol");
}

TEST(Loader, RefusesAModuleInASlotOfAnotherKind) {
  const std::string path = std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/gaitlab-terrain-flat.so";
  auto module = PluginModule::open(path);
  try {
    create_plugin<Gait>(module, Params{});
    FAIL() << "a terrain module made a gait";
  } catch (const PluginLoadError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": offers a terrain plugin (terrain.flat), but a gait plugin is needed here");
  }
}

TEST(Loader, NamesBothFilesOfADuplicateTypeName) {
  const auto registry = PluginRegistry::scan({std::string(GAITLAB_FIXTURE_DIR) + "/duplicate"});
  ASSERT_EQ(registry.problems().size(), 1u);
  const std::string& p = registry.problems().front();
  EXPECT_NE(p.find("'gait.fixture' is offered by more than one module"), std::string::npos) << p;
  EXPECT_NE(p.find(fixture("duplicate", "dup_a")), std::string::npos) << p;
  EXPECT_NE(p.find(fixture("duplicate", "dup_b")), std::string::npos) << p;
  std::string why;
  EXPECT_EQ(registry.find("gait.fixture", why), nullptr);
  EXPECT_EQ(why, p);
}

TEST(Loader, AScanKeepsGoodModulesAndReportsBrokenOnes) {
  const std::string dir = GAITLAB_FIXTURE_DIR;
  const auto registry = PluginRegistry::scan(
      {dir + "/good", dir + "/badmagic", dir + "/unresolved", dir + "/good", "/nonexistent"});
  ASSERT_EQ(registry.entries().size(), 1u);  // the second "good" is the same folder
  EXPECT_EQ(registry.problems().size(), 2u);
  std::string why;
  EXPECT_NE(registry.find("gait.fixture", why), nullptr);
  EXPECT_EQ(registry.find("gait.nothing", why), nullptr);
  EXPECT_NE(why.find("no plugin offers type 'gait.nothing'"), std::string::npos);
}

TEST(Loader, AThrowingCreateBecomesALoadErrorNamingTheFile) {
  auto module = PluginModule::open(fixture("good", "good"));
  Params params;
  params.set("cycle_time", 1.0);
  params.set("fail", true);
  try {
    create_plugin<Gait>(module, params);
    FAIL();
  } catch (const PluginLoadError& e) {
    EXPECT_EQ(std::string(e.what()), fixture("good", "good") + ": gait.fixture: asked to fail");
  }
}

TEST(Loader, ObjectsKeepTheirModuleLoaded) {
  PluginPtr<Gait> gait;
  {
    auto module = PluginModule::open(fixture("good", "good"));
    Params params;
    params.set("cycle_time", 1.0);
    params.set("fail", false);
    gait = create_plugin<Gait>(module, params);
  }  // the last named handle is gone; the object's deleter still holds the module
  EXPECT_DOUBLE_EQ(gait->cycle_time(), 1.0);
  gait.reset();
}

}  // namespace
}  // namespace gaitlab

namespace gaitlab {
namespace {

// A module with a manifest is known without being opened, and opened when its type is
// asked for; its type must then be the manifest's. A manifest of another build (another
// size) is not trusted: the module is opened at scan time instead.
TEST(Loader, AManifestNamesAModuleUntilItIsOpened) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("gaitlab_manifest_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string module = (dir / "gaitlab-gait-good.so").string();
  std::filesystem::copy_file(fixture("good", "good"), module);
  std::string manifest = make_manifest(module);
  EXPECT_NE(manifest.find("type gait.fixture\n"), std::string::npos) << manifest;
  EXPECT_FALSE(read_manifest(module).has_value());  // not written yet
  std::ofstream(manifest_path(module)) << manifest;
  const auto entry = read_manifest(module);
  ASSERT_TRUE(entry.has_value());
  EXPECT_EQ(entry->type, "gait.fixture");
  EXPECT_EQ(entry->kind, PluginKind::Gait);
  std::string why;
  EXPECT_NE(PluginRegistry::scan({dir.string()}).find("gait.fixture", why), nullptr) << why;

  // A manifest naming another type than the module offers: refused when opened.
  std::string other = manifest;
  other.replace(other.find("type gait.fixture"), 17, "type gait.othername");
  std::ofstream(manifest_path(module)) << other;
  const PluginRegistry lying = PluginRegistry::scan({dir.string()});
  EXPECT_EQ(lying.find("gait.othername", why), nullptr);
  EXPECT_NE(why.find("offers 'gait.fixture', its manifest says 'gait.othername'"),
            std::string::npos)
      << why;

  // Another build's manifest (the size differs): the module is opened and found as it is.
  std::string stale = manifest;
  const std::size_t at = stale.find("module_size ") + 12;
  stale.replace(at, stale.find('\n', at) - at, "1");
  std::ofstream(manifest_path(module)) << stale;
  EXPECT_FALSE(read_manifest(module).has_value());
  EXPECT_NE(PluginRegistry::scan({dir.string()}).find("gait.fixture", why), nullptr) << why;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace gaitlab
