# The container files (deploy/docker, deploy/docker-compose*.yml) parse without an engine.
add_test(NAME compose_config_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compose_config_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(compose_config_test PROPERTIES LABELS unit TIMEOUT 120)
