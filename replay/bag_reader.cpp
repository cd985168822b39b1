#include "replay/bag_reader.hpp"

#include <algorithm>
#include <map>

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include "common/error.hpp"
#include "replay/bag_file.hpp"

namespace pccbf::replay {

struct BagReader::Impl {
  std::string path;
  rosbag::Bag bag;
  TimeNs begin_ns = 0;
  TimeNs end_ns = 0;
  std::vector<BagTopicType> topics;
};

namespace {

TimeNs ToNs(const ros::Time& time) { return static_cast<TimeNs>(time.toNSec()); }

ros::Time FromNs(TimeNs ns) {
  ros::Time time;
  time.fromNSec(static_cast<std::uint64_t>(ns));
  return time;
}

// Streams a rosbag::View; it keeps one shared ConnectionType per connection.
class ViewSource final : public MessageSource {
 public:
  ViewSource(const rosbag::Bag& bag, const std::vector<std::string>& topics, TimeNs begin_ns, TimeNs end_ns)
      : view_(bag, rosbag::TopicQuery(topics), FromNs(begin_ns),
              end_ns == 0 ? ros::TIME_MAX : FromNs(end_ns)) {
    Start();
  }
  ViewSource(const rosbag::Bag& bag, TimeNs begin_ns, TimeNs end_ns)
      : view_(bag, FromNs(begin_ns), end_ns == 0 ? ros::TIME_MAX : FromNs(end_ns)) {
    Start();
  }

  bool Next(RawMessage* message) override {
    if (it_ == view_.end()) return false;
    const rosbag::MessageInstance& instance = *it_;
    message->topic = instance.getTopic();
    message->receive_ns = ToNs(instance.getTime());
    message->type = TypeOf(instance);
    message->bytes.resize(instance.size());
    ros::serialization::OStream stream(message->bytes.data(), static_cast<std::uint32_t>(message->bytes.size()));
    instance.write(stream);
    ++it_;
    return true;
  }

 private:
  void Start() { it_ = view_.begin(); }

  std::shared_ptr<const ConnectionType> TypeOf(const rosbag::MessageInstance& instance) {
    // The definition string lives in the bag's connection record, so its address names the
    // connection for as long as the bag is open.
    const std::string* connection = &instance.getMessageDefinition();
    auto found = types_.find(connection);
    if (found != types_.end()) return found->second;
    auto type = std::make_shared<ConnectionType>(
        ConnectionType{instance.getDataType(), instance.getMD5Sum(), instance.getMessageDefinition()});
    types_.emplace(connection, type);
    return type;
  }

  rosbag::View view_;
  rosbag::View::iterator it_;
  std::map<const std::string*, std::shared_ptr<const ConnectionType>> types_;
};

}  // namespace

BagReader::BagReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  // rosbag's own errors ("Error reading version line") say neither what is wrong nor what to do.
  RequireSoundBag(path);
  try {
    impl_->bag.open(path, rosbag::bagmode::Read);
    rosbag::View all(impl_->bag);
    if (all.size() > 0) {
      impl_->begin_ns = ToNs(all.getBeginTime());
      impl_->end_ns = ToNs(all.getEndTime());
    }
    std::map<std::string, std::string> type_by_topic;
    for (const rosbag::ConnectionInfo* connection : all.getConnections()) {
      type_by_topic[connection->topic] = connection->datatype;
    }
    for (const auto& [name, datatype] : type_by_topic) impl_->topics.push_back({name, datatype});
  } catch (const rosbag::BagException& e) {
    ThrowInputError(RosbagFailureMessage(path, e.what()));
  }
}

BagReader::~BagReader() = default;
BagReader::BagReader(BagReader&&) noexcept = default;
BagReader& BagReader::operator=(BagReader&&) noexcept = default;

const std::string& BagReader::path() const { return impl_->path; }
TimeNs BagReader::begin_ns() const { return impl_->begin_ns; }
TimeNs BagReader::end_ns() const { return impl_->end_ns; }
const std::vector<BagTopicType>& BagReader::topics() const { return impl_->topics; }

std::unique_ptr<MessageSource> BagReader::Messages(const std::vector<std::string>& topics, TimeNs begin_ns,
                                                   TimeNs end_ns) const {
  if (topics.empty()) return std::make_unique<ViewSource>(impl_->bag, begin_ns, end_ns);
  return std::make_unique<ViewSource>(impl_->bag, topics, begin_ns, end_ns);
}

}  // namespace pccbf::replay
