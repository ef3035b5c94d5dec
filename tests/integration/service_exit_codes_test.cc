// Every service's exit code on bad input, as real processes (util::ProcessSupervisor): a scenario with a
// syntax error, an invalid scenario, a missing scenario file, a negative seed are exit 2 with the reason on
// stderr (the file and line:column for a syntax error, never the parser's raw text alone); --version is exit 0
// with the project's version.
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "domain_lease.h"
#include "util/process_supervisor.h"

namespace skyshield::testing {
namespace {

using namespace std::chrono_literals;

const std::vector<std::string> kServices = {"drone_gateway", "policy", "disturbance_predictor", "safety_verifier", "mission"};

struct Outcome {
  int status = -1;
  std::string output;  ///< stdout and stderr
};

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/skyshield-exit-codes-" + name;
  std::ofstream(path) << text;
  return path;
}

Outcome RunService(const std::string& service, const std::vector<std::string>& args) {
  DomainLease domain;  // the service must fail before it joins a domain; if it does not, it joins its own
  util::ProcessSupervisor supervisor;
  util::ProcessSupervisor::Spec spec;
  spec.name = service;
  spec.executable = std::string(SKYSHIELD_SERVICES_DIR) + "/" + service + "/" + service;
  spec.args = args;
  spec.args.insert(spec.args.end(), {"--domain", std::to_string(domain.id())});
  spec.log_path = ::testing::TempDir() + "/skyshield-exit-codes-" + service + ".log";
  supervisor.Start(spec);
  Outcome outcome;
  if (auto exit = supervisor.WaitAny(20s)) {
    outcome.status = exit->status;
  } else {
    supervisor.StopAll();
    ADD_FAILURE() << service << " did not exit within 20 s";
  }
  std::ifstream log(spec.log_path);
  std::stringstream text;
  text << log.rdbuf();
  outcome.output = text.str();
  return outcome;
}

TEST(ServiceExitCodes, ScenarioSyntaxErrorIsExitTwoNamingFileLineAndColumn) {
  // Line 2, column 9: an unknown field.
  const std::string path = WriteFile("syntax.textproto", "name: \"broken\"\nworld { wals { } }\n");
  for (const std::string& service : kServices) {
    const Outcome outcome = RunService(service, {"--scenario", path});
    EXPECT_EQ(outcome.status, 2) << service << ":\n" << outcome.output;
    EXPECT_NE(outcome.output.find(service + ": " + path + ":2:"), std::string::npos) << service << ":\n" << outcome.output;
    EXPECT_NE(outcome.output.find("wals"), std::string::npos) << service << ":\n" << outcome.output;
  }
}

TEST(ServiceExitCodes, InvalidScenarioIsExitTwoNamingTheFileAndTheField) {
  const std::string path = WriteFile("invalid.textproto", "name: \"broken\"\n");  // mode, world, … missing
  for (const std::string& service : kServices) {
    const Outcome outcome = RunService(service, {"--scenario", path});
    EXPECT_EQ(outcome.status, 2) << service << ":\n" << outcome.output;
    EXPECT_NE(outcome.output.find(service + ": " + path + ": field '"), std::string::npos) << service << ":\n" << outcome.output;
  }
}

TEST(ServiceExitCodes, MissingScenarioFileIsExitTwo) {
  const std::string path = ::testing::TempDir() + "/skyshield-exit-codes-no-such-file.textproto";
  for (const std::string& service : kServices) {
    const Outcome outcome = RunService(service, {"--scenario", path});
    EXPECT_EQ(outcome.status, 2) << service << ":\n" << outcome.output;
    EXPECT_NE(outcome.output.find("no-such-file"), std::string::npos) << service << ":\n" << outcome.output;
  }
}

TEST(ServiceExitCodes, NegativeSeedIsExitTwoNotWrapped) {
  const std::string scenario = std::string(SKYSHIELD_SOURCE_DIR) + "/deploy/scenarios/canyon_small.textproto";
  for (const std::string service : {"drone_gateway", "policy"}) {
    const Outcome outcome = RunService(service, {"--scenario", scenario, "--seed", "-1"});
    EXPECT_EQ(outcome.status, 2) << service << ":\n" << outcome.output;
    EXPECT_NE(outcome.output.find("--seed"), std::string::npos) << service << ":\n" << outcome.output;
  }
}

TEST(ServiceExitCodes, UnknownOptionIsExitTwo) {
  for (const std::string& service : kServices) {
    const Outcome outcome = RunService(service, {"--no-such-option"});
    EXPECT_EQ(outcome.status, 2) << service << ":\n" << outcome.output;
  }
}

// The chaos test's fault hook (dds/test_faults.h): a bad SKYSHIELD_TEST_FAULT_DELAY_MS stops every service at
// start-up, before it joins a domain.
TEST(ServiceExitCodes, BadTestFaultDelayIsExitTwoNamingTheVariable) {
  const std::string scenario = std::string(SKYSHIELD_SOURCE_DIR) + "/deploy/scenarios/canyon_small.textproto";
  ASSERT_EQ(setenv("SKYSHIELD_TEST_FAULT_DELAY_MS", "5ms", 1), 0);  // inherited by the services started below
  for (const std::string& service : kServices) {
    const Outcome outcome = RunService(service, {"--scenario", scenario});
    EXPECT_EQ(outcome.status, 2) << service << ":\n" << outcome.output;
    EXPECT_NE(outcome.output.find(service + ": field 'SKYSHIELD_TEST_FAULT_DELAY_MS'"), std::string::npos)
        << service << ":\n" << outcome.output;
  }
  unsetenv("SKYSHIELD_TEST_FAULT_DELAY_MS");
}

TEST(ServiceExitCodes, VersionIsExitZeroWithTheProjectsVersion) {
  for (const std::string& service : kServices) {
    const Outcome outcome = RunService(service, {"--version"});
    EXPECT_EQ(outcome.status, 0) << service << ":\n" << outcome.output;
    EXPECT_NE(outcome.output.find(SKYSHIELD_VERSION), std::string::npos) << service << ":\n" << outcome.output;
  }
}

}  // namespace
}  // namespace skyshield::testing
