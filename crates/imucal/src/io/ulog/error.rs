//! What can go wrong reading a ULog ([`UlogError`]), and what the reader works around
//! ([`UlogWarning`]), in both languages.

crate::messages! {
    /// Why a ULog file cannot be read.
    #[derive(Debug, Clone, PartialEq)]
    pub enum UlogError about File impl Error {
        BadMagic => "ulog.bad_magic",
            en: "the file does not start with ULog's magic bytes (\"ULog\" 01 12 35): it is not a PX4 ULog file; choose the .ulg file from the SD card's log folder",
            zh: "文件开头不是 ULog 的标识字节（\"ULog\" 01 12 35）：它不是 PX4 的 ULog 文件；请从 SD 卡的 log 文件夹选择 .ulg 文件";
        UnsupportedVersion { version: u8 } => "ulog.version",
            en: "the ULog file has version {version}; this lab reads versions 0 and 1: update the lab, or convert the log with pyulog",
            zh: "ULog 文件版本为 {version}；本实验只读取版本 0 和 1：请更新本实验，或用 pyulog 转换该日志";
        Truncated { offset: usize, needed: usize } => "ulog.truncated",
            en: "the ULog file ends at byte {offset}, before its definitions are complete ({needed} bytes needed): copy the whole .ulg from the SD card again",
            zh: "ULog 文件在第 {offset} 字节处结束，定义部分尚不完整（需要 {needed} 字节）：请从 SD 卡重新复制完整的 .ulg";
        IncompatibleFlags { flags: u64 } => "ulog.incompatible_flags",
            en: "the ULog file sets incompatible flags ({flags:#018x}) that this lab does not know: it was written by a newer PX4; convert it with pyulog",
            zh: "ULog 文件设置了本实验不认识的不兼容标志（{flags:#018x}）：它由更新版本的 PX4 写入；请用 pyulog 转换";
        BadMessage { offset: usize, kind: &'static str } => "ulog.bad_message",
            en: "the ULog file's {kind} message at byte {offset} is malformed: the file is damaged; copy it from the SD card again",
            zh: "ULog 文件第 {offset} 字节处的 {kind} 消息格式错误：文件已损坏；请从 SD 卡重新复制";
        BadFormat { text: String } => "ulog.bad_format",
            en: "the ULog file has a malformed message format (\"{text}\"): the file is damaged",
            zh: "ULog 文件中有格式错误的消息定义（\"{text}\"）：文件已损坏";
        UnknownFormat { name: String } => "ulog.unknown_format",
            en: "the ULog file refers to a message format \"{name}\" it never defines: the file is damaged or cut; copy it from the SD card again",
            zh: "ULog 文件引用了从未定义的消息格式 \"{name}\"：文件已损坏或被截断；请从 SD 卡重新复制";
        FormatTooLarge { name: String } => "ulog.format_too_large",
            en: "the ULog format \"{name}\" nests too deeply, contains itself or is larger than a ULog message can be: the file is damaged",
            zh: "ULog 格式 \"{name}\" 嵌套过深、包含自身或超过了 ULog 消息的最大长度：文件已损坏";
        NoTimestamp { name: String } => "ulog.no_timestamp",
            en: "the ULog topic \"{name}\" has no uint64_t timestamp field, which every logged topic must have: the file is damaged",
            zh: "ULog 主题 \"{name}\" 没有每个记录主题都必须有的 uint64_t timestamp 字段：文件已损坏";
        TopicMissing { wanted: String, present: String } => "ulog.topic_missing",
            let wanted_zh = wanted.split(" or ").collect::<Vec<_>>().join(" 或 ");
            en: "the ULog file has no {wanted} data (topics with data: {present}); log {wanted} (PX4 logs it by default) and record again, or choose another topic",
            zh: "ULog 文件中没有 {wanted_zh} 的数据（有数据的主题：{present}）；请记录 {wanted_zh}（PX4 默认会记录）后重新录制，或选择其他主题";
        InstanceMissing { topic: String, instance: u8, present: String } => "ulog.instance_missing",
            en: "the ULog topic {topic} has no instance {instance} with data (instances: {present}); choose one of those",
            zh: "ULog 主题 {topic} 没有带数据的实例 {instance}（现有实例：{present}）；请选择其中之一";
        UnsupportedTopic { topic: String, known: String } => "ulog.unsupported_topic",
            en: "the topic \"{topic}\" is not one the lab can fit; use one of {known}",
            zh: "主题 \"{topic}\" 不是本实验能拟合的主题；请使用 {known} 之一";
        MissingField { topic: String, field: String } => "ulog.missing_field",
            en: "the ULog topic {topic} lacks the field {field}: the log was written by a PX4 version whose {topic} differs; choose another topic",
            zh: "ULog 主题 {topic} 缺少字段 {field}：写入该日志的 PX4 版本中 {topic} 的定义不同；请选择其他主题";
    }
}

crate::messages! {
    /// What the reader worked around.
    #[derive(Debug, Clone, PartialEq, Eq)]
    pub enum UlogWarning about File impl Error {
        CutOff { offset: usize, bytes: usize } => "ulog.cut_off",
            en: "the ULog file ends inside a message at byte {offset} (the last {bytes} bytes were not read): the log was cut off, as when the board loses power; everything before it was read",
            zh: "ULog 文件在第 {offset} 字节处的一条消息中间结束（最后 {bytes} 字节未读取）：日志被截断，如同飞控断电；之前的内容均已读取";
        Resynced { offset: usize, skipped: usize } => "ulog.resynced",
            en: "the ULog file is damaged at byte {offset}: {skipped} bytes were skipped to the next sync marker",
            zh: "ULog 文件在第 {offset} 字节处损坏：跳过了 {skipped} 字节，直到下一个同步标记";
        Damaged { offset: usize, bytes: usize } => "ulog.damaged",
            en: "the ULog file is damaged at byte {offset} and has no sync marker after it: the last {bytes} bytes were not read",
            zh: "ULog 文件在第 {offset} 字节处损坏，之后没有同步标记：最后 {bytes} 字节未读取";
        UnknownIds { messages: usize } => "ulog.unknown_ids",
            en: "{messages} ULog data messages name a message id that was never subscribed and were skipped: the file is probably damaged",
            zh: "{messages} 条 ULog 数据消息的消息号从未被订阅，已跳过：文件可能已损坏";
        WrongSize { messages: usize } => "ulog.wrong_size",
            en: "{messages} ULog data messages have a size their format does not allow and were skipped: the file is probably damaged",
            zh: "{messages} 条 ULog 数据消息的长度与其格式不符，已跳过：文件可能已损坏";
    }
}
