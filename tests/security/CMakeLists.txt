# common/security: the least-privilege table, the governance and permissions documents, the PKI and the checks of
# a participant's files (with `openssl` as the independent verifier where it is installed).
skyshield_add_test(security_test
  SOURCES access_table_test.cc documents_test.cc pki_test.cc
  DEPS skyshield::security skyshield::dds)

# --security through the local stack (every service and the recorder) and the participant's dds.sec.* properties.
skyshield_add_test(stack_security_test
  SOURCES stack_security_test.cc
  DEPS skyshield_fly skyshield::security skyshield::dds)

# The attacker of security_integration_test: joins a domain, forges a command for every state it sees.
add_executable(forging_attacker forging_attacker.cc)
target_link_libraries(forging_attacker PRIVATE skyshield::dds CLI11::CLI11)

add_test(NAME security_integration_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/security_test.sh $<TARGET_FILE:skyshield> $<TARGET_FILE:forging_attacker>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(security_integration_test PROPERTIES LABELS integration TIMEOUT 900 RUN_SERIAL TRUE)

add_test(NAME security_files_cli_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/security_files_cli_test.sh $<TARGET_FILE:skyshield> ${PROJECT_BINARY_DIR}/services
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(security_files_cli_test PROPERTIES LABELS integration TIMEOUT 120)
