#pragma once

#include <chrono>

#include "security/pki_layout.h"

namespace skyshield::security {

/// Checks one participant's security files the way Fast DDS's plugins will use them, so that a bad file is named
/// before any participant exists (Fast DDS itself only logs that the participant could not be created):
///   - every file exists and is readable;
///   - the identity CA and the permissions CA are valid certificates at `now`;
///   - the identity certificate was issued by the identity CA and is valid at `now` (not expired, not yet
///     valid: the reason names its notAfter/notBefore window);
///   - the private key is the certificate's;
///   - the governance and the permissions verify as S/MIME documents signed by the permissions CA;
///   - the permissions grant the certificate's subject and are within their validity at `now`.
/// @throws util::InputError (exit 2 in every main) "<file>: <reason>" for the first file that fails.
void CheckIdentityFiles(const IdentityFiles& files, std::chrono::system_clock::time_point now);

}  // namespace skyshield::security
