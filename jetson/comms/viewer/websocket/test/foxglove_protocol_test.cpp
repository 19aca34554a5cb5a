#include "cyclops/comms/viewer/foxglove_protocol.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace cyclops::comms::viewer::foxglove {
namespace {

using nlohmann::json;

TEST(FoxgloveProtocol, ServerInfoNamesTheServerAndItsCapabilities) {
  const json info = json::parse(EncodeServerInfo({"cyclops", {"services"}, "42"}));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "cyclops");
  EXPECT_EQ(info["capabilities"], json::array({"services"}));
  EXPECT_EQ(info["supportedEncodings"], json::array({"json"}));
  EXPECT_TRUE(info["metadata"].is_object());
  EXPECT_EQ(info["sessionId"], "42");
}

TEST(FoxgloveProtocol, AdvertiseCarriesEachChannelsTopicEncodingAndSchema) {
  ChannelSpec spec;
  spec.topic = "/lv/state";
  spec.schema_name = "cyclops.TruckState";
  spec.schema = R"({"type":"object"})";
  const AdvertisedChannel channels[] = {{7, spec}};
  const json message = json::parse(EncodeAdvertise(channels));
  EXPECT_EQ(message["op"], "advertise");
  ASSERT_EQ(message["channels"].size(), 1u);
  const json& channel = message["channels"][0];
  EXPECT_EQ(channel["id"], 7);
  EXPECT_EQ(channel["topic"], "/lv/state");
  EXPECT_EQ(channel["encoding"], "json");
  EXPECT_EQ(channel["schemaName"], "cyclops.TruckState");
  EXPECT_EQ(channel["schema"], R"({"type":"object"})");
  EXPECT_EQ(channel["schemaEncoding"], "jsonschema");
}

TEST(FoxgloveProtocol, AdvertiseSurvivesInvalidUtf8) {
  ChannelSpec spec;
  spec.topic = "/bad\xff";
  const AdvertisedChannel channels[] = {{1, spec}};
  const json message = json::parse(EncodeAdvertise(channels), nullptr, false);
  ASSERT_FALSE(message.is_discarded());
  EXPECT_EQ(message["channels"][0]["topic"].get<std::string>().substr(0, 4), "/bad");
}

TEST(FoxgloveProtocol, AdvertiseServicesDescribesRequestAndResponse) {
  ServiceSpec spec{"/center/set_speed",        "cyclops.SetSpeed",
                   "cyclops.SetSpeedRequest",  "{}",
                   "cyclops.SetSpeedResponse", "{\"type\":\"object\"}"};
  const AdvertisedService services[] = {{3, spec}};
  const json message = json::parse(EncodeAdvertiseServices(services));
  EXPECT_EQ(message["op"], "advertiseServices");
  const json& service = message["services"][0];
  EXPECT_EQ(service["id"], 3);
  EXPECT_EQ(service["name"], "/center/set_speed");
  EXPECT_EQ(service["type"], "cyclops.SetSpeed");
  EXPECT_EQ(service["request"]["encoding"], "json");
  EXPECT_EQ(service["request"]["schemaName"], "cyclops.SetSpeedRequest");
  EXPECT_EQ(service["request"]["schemaEncoding"], "jsonschema");
  EXPECT_EQ(service["response"]["schema"], "{\"type\":\"object\"}");
  EXPECT_EQ(service["requestSchema"], "{}");
}

TEST(FoxgloveProtocol, StatusAndServiceCallFailure) {
  const json status = json::parse(EncodeStatus(StatusLevel::kError, "no such channel"));
  EXPECT_EQ(status, json({{"op", "status"}, {"level", 2}, {"message", "no such channel"}}));
  const json failure = json::parse(EncodeServiceCallFailure(3, 9, "refused"));
  EXPECT_EQ(
      failure,
      json(
          {{"op", "serviceCallFailure"}, {"serviceId", 3}, {"callId", 9}, {"message", "refused"}}));
}

TEST(FoxgloveProtocol, MessageDataHeaderIsLittleEndian) {
  const auto header = EncodeMessageDataHeader(0x04030201u, 0x0807060504030201ull);
  const std::array<std::uint8_t, 13> expected = {0x01, 0x01, 0x02, 0x03, 0x04, 0x01, 0x02,
                                                 0x03, 0x04, 0x05, 0x06, 0x07, 0x08};
  EXPECT_EQ(header, expected);
}

TEST(FoxgloveProtocol, ServiceCallResponseLayout) {
  const std::uint8_t data[] = {'{', '}'};
  const auto bytes = EncodeServiceCallResponse(1, 0x0102, "json", data);
  const std::vector<std::uint8_t> expected = {0x03, 1, 0, 0,   0,   0x02, 0x01, 0,   0,  4,
                                              0,    0, 0, 'j', 's', 'o',  'n',  '{', '}'};
  EXPECT_EQ(bytes, expected);
}

TEST(FoxgloveProtocol, DecodesSubscribeAndUnsubscribe) {
  auto subscribe = DecodeClientText(
      R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":1},{"id":5,"channelId":2}]})");
  ASSERT_TRUE(subscribe.ok()) << subscribe.status().message();
  const auto& subs = std::get<Subscribe>(*subscribe).subscriptions;
  ASSERT_EQ(subs.size(), 2u);
  EXPECT_EQ(subs[1].id, 5u);
  EXPECT_EQ(subs[1].channel_id, 2u);

  auto unsubscribe = DecodeClientText(R"({"op":"unsubscribe","subscriptionIds":[0,5]})");
  ASSERT_TRUE(unsubscribe.ok());
  EXPECT_EQ(std::get<Unsubscribe>(*unsubscribe).subscription_ids,
            (std::vector<std::uint32_t>{0, 5}));
}

TEST(FoxgloveProtocol, RefusesMalformedTextWithAReason) {
  const char* bad[] = {
      "{not json",
      "[1,2]",
      R"({"subscriptions":[]})",
      R"({"op":7})",
      R"({"op":"advertise","channels":[]})",
      R"({"op":"subscribe"})",
      R"({"op":"subscribe","subscriptions":[{"id":1}]})",
      R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
      R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})",
      R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})",
      R"({"op":"subscribe","subscriptions":[{"id":"1","channelId":1}]})",
      R"({"op":"unsubscribe","subscriptionIds":"1"})",
      R"({"op":"unsubscribe","subscriptionIds":[null]})",
  };
  for (const char* text : bad) {
    const auto decoded = DecodeClientText(text);
    EXPECT_FALSE(decoded.ok()) << text;
    EXPECT_FALSE(decoded.status().message().empty()) << text;
  }
}

TEST(FoxgloveProtocol, DecodesServiceCallRequest) {
  const std::vector<std::uint8_t> bytes = {0x02, 3, 0, 0,   0,   9,   0,   0,   0,  4,
                                           0,    0, 0, 'j', 's', 'o', 'n', '{', '}'};
  const auto decoded = DecodeClientBinary(bytes);
  ASSERT_TRUE(decoded.ok()) << decoded.status().message();
  const auto& call = std::get<ServiceCallRequest>(*decoded);
  EXPECT_EQ(call.service_id, 3u);
  EXPECT_EQ(call.call_id, 9u);
  EXPECT_EQ(call.encoding, "json");
  EXPECT_EQ(call.data, "{}");
}

TEST(FoxgloveProtocol, RefusesTruncatedOrUnknownBinary) {
  const std::vector<std::vector<std::uint8_t>> bad = {
      {},
      {0x01, 1, 0, 0, 0},                                      // client publish: not offered
      {0x02, 3, 0, 0, 0, 9, 0, 0},                             // header cut short
      {0x02, 3, 0, 0, 0, 9, 0, 0, 0, 9, 0, 0, 0, 'j'},         // encoding runs past the end
      {0x02, 3, 0, 0, 0, 9, 0, 0, 0, 0xff, 0xff, 0xff, 0xff},  // huge encoding length
  };
  for (const auto& bytes : bad) {
    EXPECT_FALSE(DecodeClientBinary(bytes).ok()) << bytes.size();
  }
}

TEST(FoxgloveProtocol, FindsTheSubprotocolInTheOfferedList) {
  EXPECT_TRUE(OffersSubprotocol("foxglove.websocket.v1"));
  EXPECT_TRUE(OffersSubprotocol("other, foxglove.websocket.v1"));
  EXPECT_TRUE(OffersSubprotocol(" foxglove.websocket.v1 ,x"));
  EXPECT_FALSE(OffersSubprotocol(""));
  EXPECT_FALSE(OffersSubprotocol("foxglove.websocket.v2"));
  EXPECT_FALSE(OffersSubprotocol("foxglove.websocket.v1x, ,"));
}

}  // namespace
}  // namespace cyclops::comms::viewer::foxglove
