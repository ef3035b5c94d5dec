# DDS Security's files, without DDS: who may publish and subscribe what (the least-privilege table), the
# governance and permissions documents made from it, the PKI (an ECDSA P-256 CA, certificates, S/MIME
# signatures; OpenSSL's library) and the checks a process makes on its files before it joins a domain.
find_package(OpenSSL 3 REQUIRED)
skyshield_add_library(security
  SOURCES access_table.cc governance_document.cc permissions_document.cc pki_layout.cc certificate_authority.cc
          identity_files_check.cc pki_directory.cc
  DEPS skyshield::util OpenSSL::Crypto)
