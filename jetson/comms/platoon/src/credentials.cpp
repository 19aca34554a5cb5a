#include "cyclops/comms/platoon/credentials.hpp"

#include <openssl/bn.h>
#include <openssl/ec.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <cstdio>
#include <cstring>
#include <filesystem>

namespace cyclops::comms::platoon {
namespace {

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Pkey = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using MdCtx = std::unique_ptr<EVP_MD_CTX, Deleter<EVP_MD_CTX, EVP_MD_CTX_free>>;
using EcSig = std::unique_ptr<ECDSA_SIG, Deleter<ECDSA_SIG, ECDSA_SIG_free>>;

// An identity key: EC on P-256, as DDS Security's builtin authentication takes it.
bool IsP256(EVP_PKEY* key) {
  if (key == nullptr || EVP_PKEY_id(key) != EVP_PKEY_EC) {
    return false;
  }
  std::array<char, 64> curve{};
  std::size_t length = 0;
  return EVP_PKEY_get_utf8_string_param(key, "group", curve.data(), curve.size(), &length) == 1 &&
         std::string(curve.data(), length) == "prime256v1";
}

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
  Result<SecurityFiles> files = SecurityFilesIn(dir, self);
  if (!files.ok()) {
    return files.status();
  }
  const std::string ca_path = files->identity_ca;
  const Cert ca = ReadCertificate(ca_path);
  if (!ca) {
    return Refuse("credentials: " + ca_path + ": no CA certificate");
  }
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca.get());

  std::shared_ptr<PlatoonCredentials> c(new PlatoonCredentials());
  c->self_ = self;
  c->security_ = *files;
  const std::string key_path = files->private_key;
  Pkey own = ReadPrivateKey(key_path);
  if (!IsP256(own.get())) {
    return Refuse("credentials: " + key_path + ": no ECDSA P-256 private key");
  }
  c->own_ = std::make_unique<Key>(Key{std::move(own)});

  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const fs::path& p = entry.path();
    if (p.extension() != ".pem" || p.filename() == "identity_ca.pem" ||
        p.filename() == "permissions_ca.pem") {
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
    if (cn != p.stem().string()) {
      return Refuse("credentials: " + p.string() + ": its name '" + cn + "' is not '" +
                    p.stem().string() + "'");
    }
    Pkey pub(X509_get_pubkey(cert.get()));
    if (!IsP256(pub.get())) {
      return Refuse("credentials: " + p.string() + ": not an ECDSA P-256 certificate");
    }
    c->peers_[p.stem().string()] = std::make_unique<Key>(Key{std::move(pub)});
  }
  if (ec) {
    return Refuse("credentials: " + dir + ": " + ec.message());
  }
  const auto mine = c->peers_.find(self);
  if (mine == c->peers_.end()) {
    return Refuse("credentials: " + dir + ": no certificate for " + self);
  }
  if (EVP_PKEY_eq(mine->second->pkey.get(), c->own_->pkey.get()) != 1) {
    return Refuse("credentials: " + key_path + ": not the key of " + self + ".pem");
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
  Signature signature{};  // all zero never verifies
  MdCtx ctx(EVP_MD_CTX_new());
  std::array<std::uint8_t, 80> der{};  // a P-256 signature in DER takes at most 72
  std::size_t length = der.size();
  if (EVP_DigestSignInit(ctx.get(), nullptr, EVP_sha256(), nullptr, own_->pkey.get()) != 1 ||
      EVP_DigestSign(ctx.get(), der.data(), &length, bytes.data(), bytes.size()) != 1) {
    return signature;
  }
  const unsigned char* at = der.data();
  const EcSig sig(d2i_ECDSA_SIG(nullptr, &at, static_cast<long>(length)));
  if (!sig || BN_bn2binpad(ECDSA_SIG_get0_r(sig.get()), signature.data(), 32) != 32 ||
      BN_bn2binpad(ECDSA_SIG_get0_s(sig.get()), signature.data() + 32, 32) != 32) {
    signature.fill(0);
  }
  return signature;
}

bool PlatoonCredentials::Verify(const std::string& signer, std::span<const std::uint8_t> bytes,
                                const Signature& signature) const {
  const auto it = peers_.find(signer);
  if (it == peers_.end()) {
    return false;
  }
  EcSig sig(ECDSA_SIG_new());
  BIGNUM* r = BN_bin2bn(signature.data(), 32, nullptr);
  BIGNUM* s = BN_bin2bn(signature.data() + 32, 32, nullptr);
  if (!sig || r == nullptr || s == nullptr || ECDSA_SIG_set0(sig.get(), r, s) != 1) {
    BN_free(r);
    BN_free(s);
    return false;
  }
  unsigned char* der = nullptr;
  const int length = i2d_ECDSA_SIG(sig.get(), &der);
  if (length <= 0) {
    return false;
  }
  MdCtx ctx(EVP_MD_CTX_new());
  const bool ok = EVP_DigestVerifyInit(ctx.get(), nullptr, EVP_sha256(), nullptr,
                                       it->second->pkey.get()) == 1 &&
                  EVP_DigestVerify(ctx.get(), der, static_cast<std::size_t>(length), bytes.data(),
                                   bytes.size()) == 1;
  OPENSSL_free(der);
  return ok;
}

std::vector<std::uint8_t> SignedBytes(const WireState& s) {
  std::vector<std::uint8_t> out;
  out.reserve(128);
  constexpr std::string_view kTag = "cyclops/truck_state/3";
  out.insert(out.end(), kTag.begin(), kTag.end());
  Put(out, s.truck_id);
  Put(out, s.sequence_number);
  Put(out, s.stamp_ns);
  Put(out, s.mode);
  Put(out, s.faults);
  Put(out, s.cause);
  for (const double v :
       {s.speed_mps, s.reference_mps, s.gap_m, s.gap_reference_m, s.lane_offset_m,
        s.lane_keeping_error_m, s.target_speed_mps, s.target_gap_m, s.path_curvature_per_m}) {
    Put(out, v);
  }
  Put(out, static_cast<std::uint8_t>(s.stop_platoon ? 1 : 0));
  return out;
}

std::vector<std::uint8_t> SignedBytes(const WireEvent& e) {
  std::vector<std::uint8_t> out;
  out.reserve(160);
  constexpr std::string_view kTag = "cyclops/platoon_event/1";
  out.insert(out.end(), kTag.begin(), kTag.end());
  Put(out, e.truck_id);
  Put(out, e.sequence_number);
  Put(out, e.stamp_ns);
  Put(out, e.mode);
  Put(out, e.previous_mode);
  Put(out, e.faults);
  Put(out, e.cause);
  const std::string text = WireString(e.text, sizeof e.text);
  Put(out, static_cast<std::uint32_t>(text.size()));
  out.insert(out.end(), text.begin(), text.end());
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

void SignInPlace(const PlatoonCredentials& credentials, WireEvent& event) {
  SignWire(credentials, event);
}

bool Authentic(const PlatoonCredentials& credentials, const WireState& state) {
  return VerifyWire(credentials, TruckName(state.truck_id), state);
}

bool Authentic(const PlatoonCredentials& credentials, const WireEvent& event) {
  return VerifyWire(credentials, TruckName(event.truck_id), event);
}

DdsOptions Secured(DdsOptions options, const PlatoonCredentials& credentials) {
  options.security = credentials.security();
  options.role = RoleOf(credentials.self());
  return options;
}

}  // namespace cyclops::comms::platoon
