skyshield_add_library(learning
  SOURCES
    proto/policy_checkpoint.proto
    sgd_regressor.cc
    online_standard_scaler.cc
    experience_log.cc
    dlu_samples.cc
    dlu_config.cc
    disturbance_coverage.cc
    window_validity.cc
    k_sigma_calibrator.cc
    adaptive_conformal_scale.cc
    disturbance_learning_unit.cc
    gaussian_mlp_policy.cc
    adam_optimizer.cc
    learning_controller.cc
    policy_checkpoint.cc
    hover_linear_model.cc
  DEPS Eigen3::Eigen protobuf::libprotobuf nlohmann_json::nlohmann_json skyshield::util)

# The checkpoint schema is compiled into the build tree: <build>/generated/learning/proto/, so the
# header is included as "learning/proto/policy_checkpoint.pb.h". APPEND_PATH makes protoc see the
# file as "policy_checkpoint.proto" (its name in the descriptor pool), so the generated .pb.cc
# finds its own header beside it.
set(SKYSHIELD_LEARNING_PROTO_OUT ${PROJECT_BINARY_DIR}/generated/learning/proto)
file(MAKE_DIRECTORY ${SKYSHIELD_LEARNING_PROTO_OUT})
protobuf_generate(TARGET skyshield_learning LANGUAGE cpp APPEND_PATH
                  PROTOC_OUT_DIR ${SKYSHIELD_LEARNING_PROTO_OUT})
target_include_directories(skyshield_learning PUBLIC ${PROJECT_BINARY_DIR}/generated)
# Generated code is not ours to keep warning-free.
set_source_files_properties(${SKYSHIELD_LEARNING_PROTO_OUT}/policy_checkpoint.pb.cc
                            PROPERTIES COMPILE_OPTIONS "-w")
