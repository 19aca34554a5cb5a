#include "cyclops/comms/platoon/credentials.hpp"

#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <cstdio>
#include <cstring>
#include <filesystem>

namespace cyclops::comms::platoon {
namespace {

constexpr const char* kNamePrefix = "cyclops ";

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Pkey = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using MdCtx = std::unique_ptr<EVP_MD_CTX, Deleter<EVP_MD_CTX, EVP_MD_CTX_free>>;

Status Refuse(const std::string& what) {
  return {StatusCode::kPermissionDenied, what};
}

Cert ReadCertificate(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (f == nullptr) {
    return nullptr;
  }
  Cert cert(PEM_read_X509(f, nullptr, nullptr, nullptr));
  std::fclose(f);
  return cert;
}

Pkey ReadPrivateKey(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (f == nullptr) {
    return nullptr;
  }
  Pkey key(PEM_read_PrivateKey(f, nullptr, nullptr, nullptr));
  std::fclose(f);
  return key;
}

std::string CommonName(X509* cert) {
  std::array<char, 256> cn{};
  const int n = X509_NAME_get_text_by_NID(X509_get_subject_name(cert), NID_commonName, cn.data(),
                                          static_cast<int>(cn.size()));
  return n > 0 ? std::string(cn.data(), static_cast<std::size_t>(n)) : std::string();
}

// Little-endian appends.
template <class T>
void Put(std::vector<std::uint8_t>& out, T value) {
  std::array<std::uint8_t, sizeof(T)> bytes{};
  std::memcpy(bytes.data(), &value, sizeof(T));  // x86-64 and aarch64 are little-endian
  out.insert(out.end(), bytes.begin(), bytes.end());
}

}  // namespace

struct PlatoonCredentials::Key {
  Pkey pkey;
};

PlatoonCredentials::~PlatoonCredentials() = default;

Result<std::shared_ptr<const PlatoonCredentials>> PlatoonCredentials::Load(
    const std::string& dir, const std::string& self) {
  namespace fs = std::filesystem;
  const std::string ca_path = (fs::path(dir) / "ca.pem").string();
  const Cert ca = ReadCertificate(ca_path);
  if (!ca) {
    return Refuse("credentials: " + ca_path + ": no CA certificate");
  }
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca.get());

  std::shared_ptr<PlatoonCredentials> c(new PlatoonCredentials());
  c->self_ = self;
  const std::string key_path = (fs::path(dir) / (self + ".key")).string();
  Pkey own = ReadPrivateKey(key_path);
  if (!own || EVP_PKEY_id(own.get()) != EVP_PKEY_ED25519) {
    return Refuse("credentials: " + key_path + ": no Ed25519 private key");
  }
  c->own_ = std::make_unique<Key>(Key{std::move(own)});

  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const fs::path& p = entry.path();
    if (p.extension() != ".pem" || p.filename() == "ca.pem") {
      continue;
    }
    const Cert cert = ReadCertificate(p.string());
    if (!cert) {
      return Refuse("credentials: " + p.string() + ": not a certificate");
    }
    StoreCtx ctx(X509_STORE_CTX_new());
    X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
    if (X509_verify_cert(ctx.get()) != 1) {
      return Refuse("credentials: " + p.string() + ": not signed by " + ca_path + " (" +
                    X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + ")");
    }
    const std::string cn = CommonName(cert.get());
    if (!cn.starts_with(kNamePrefix) || cn.substr(std::strlen(kNamePrefix)) != p.stem().string()) {
      return Refuse("credentials: " + p.string() + ": its name '" + cn + "' is not 'cyclops " +
                    p.stem().string() + "'");
    }
    Pkey pub(X509_get_pubkey(cert.get()));
    if (!pub || EVP_PKEY_id(pub.get()) != EVP_PKEY_ED25519) {
      return Refuse("credentials: " + p.string() + ": not an Ed25519 certificate");
    }
    c->peers_[p.stem().string()] = std::make_unique<Key>(Key{std::move(pub)});
  }
  if (ec) {
    return Refuse("credentials: " + dir + ": " + ec.message());
  }
  if (c->peers_.find(self) == c->peers_.end()) {
    return Refuse("credentials: " + dir + ": no certificate for " + self);
  }
  return std::shared_ptr<const PlatoonCredentials>(std::move(c));
}

std::vector<std::string> PlatoonCredentials::known() const {
  std::vector<std::string> names;
  for (const auto& [name, key] : peers_) {
    names.push_back(name);
  }
  return names;
}

Signature PlatoonCredentials::Sign(std::span<const std::uint8_t> bytes) const {
  Signature signature{};
  MdCtx ctx(EVP_MD_CTX_new());
  std::size_t length = signature.size();
  if (EVP_DigestSignInit(ctx.get(), nullptr, nullptr, nullptr, own_->pkey.get()) != 1 ||
      EVP_DigestSign(ctx.get(), signature.data(), &length, bytes.data(), bytes.size()) != 1) {
    signature.fill(0);  // never verifies
  }
  return signature;
}

bool PlatoonCredentials::Verify(const std::string& signer, std::span<const std::uint8_t> bytes,
                                const Signature& signature) const {
  const auto it = peers_.find(signer);
  if (it == peers_.end()) {
    return false;
  }
  MdCtx ctx(EVP_MD_CTX_new());
  return EVP_DigestVerifyInit(ctx.get(), nullptr, nullptr, nullptr, it->second->pkey.get()) == 1 &&
         EVP_DigestVerify(ctx.get(), signature.data(), signature.size(), bytes.data(),
                          bytes.size()) == 1;
}

std::vector<std::uint8_t> SignedBytes(const WireState& s) {
  std::vector<std::uint8_t> out;
  out.reserve(128);
  constexpr std::string_view kTag = "cyclops/truck_state/2";
  out.insert(out.end(), kTag.begin(), kTag.end());
  Put(out, s.truck_id);
  Put(out, s.sequence_number);
  Put(out, s.stamp_ns);
  Put(out, s.mode);
  Put(out, s.faults);
  Put(out, s.cause);
  for (const double v :
       {s.speed_mps, s.reference_mps, s.gap_m, s.gap_reference_m, s.lateral_error_m,
        s.target_speed_mps, s.target_gap_m, s.path_curvature_per_m}) {
    Put(out, v);
  }
  Put(out, static_cast<std::uint8_t>(s.stop_platoon ? 1 : 0));
  return out;
}

std::vector<std::uint8_t> SignedBytes(const WireCommand& c) {
  std::vector<std::uint8_t> out;
  out.reserve(96);
  constexpr std::string_view kTag = "cyclops/platoon_command/1";
  out.insert(out.end(), kTag.begin(), kTag.end());
  Put(out, c.sequence_number);
  Put(out, c.stamp_ns);
  Put(out, c.target_speed_mps);
  Put(out, c.target_gap_m);
  Put(out, static_cast<std::uint8_t>(c.emergency_stop ? 1 : 0));
  Put(out, static_cast<std::uint8_t>(c.clear_emergency_stop ? 1 : 0));
  const std::string issuer = WireString(c.issuer, sizeof c.issuer);
  Put(out, static_cast<std::uint32_t>(issuer.size()));
  out.insert(out.end(), issuer.begin(), issuer.end());
  return out;
}

namespace {

template <class Wire>
void SignWire(const PlatoonCredentials& credentials, Wire& wire) {
  const Signature s = credentials.Sign(SignedBytes(wire));
  std::memcpy(wire.signature, s.data(), s.size());
}

template <class Wire>
bool VerifyWire(const PlatoonCredentials& credentials, const std::string& signer,
                const Wire& wire) {
  Signature s{};
  std::memcpy(s.data(), wire.signature, s.size());
  return credentials.Verify(signer, SignedBytes(wire), s);
}

}  // namespace

void SignInPlace(const PlatoonCredentials& credentials, WireState& state) {
  SignWire(credentials, state);
}

void SignInPlace(const PlatoonCredentials& credentials, WireCommand& command) {
  SignWire(credentials, command);
}

bool Authentic(const PlatoonCredentials& credentials, const WireState& state) {
  return VerifyWire(credentials, TruckName(state.truck_id), state);
}

bool Authentic(const PlatoonCredentials& credentials, const WireCommand& command) {
  return VerifyWire(credentials, "center", command);
}

}  // namespace cyclops::comms::platoon
