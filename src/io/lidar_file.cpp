#include "liraco/io/lidar_file.hpp"

#include "liraco/io/file_bytes.hpp"
#include "liraco/io/lidar_bin.hpp"
#include "liraco/io/lidar_pcd.hpp"
#include "liraco/io/lidar_text.hpp"

namespace liraco {
namespace {

LidarBinLayout bin_layout(LidarFileFormat format) {
  return format == LidarFileFormat::kOrrPlanar ? LidarBinLayout::kOrrPlanar
         : format == LidarFileFormat::kBoreas6 ? LidarBinLayout::kBoreas6
                                               : LidarBinLayout::kXyzi;
}

}  // namespace

LidarScan load_lidar_file(const std::string& path, LidarFileFormat format, std::int64_t time_us) {
  LidarScan scan;
  if (format == LidarFileFormat::kText)
    scan = parse_lidar_text(read_file_text(path), path);
  else if (format == LidarFileFormat::kPcd)
    scan = decode_lidar_pcd(read_file_bytes(path), path);
  else
    scan = decode_lidar_bin(read_file_bytes(path), bin_layout(format), path);
  scan.time_us = time_us;
  return scan;
}

void write_lidar_file(const std::string& path, const LidarScan& scan, LidarFileFormat format) {
  if (format == LidarFileFormat::kText) {
    write_file_atomically(path, format_lidar_text(scan));
  } else if (format == LidarFileFormat::kPcd) {
    const std::vector<std::uint8_t> bytes = encode_lidar_pcd(scan, true);
    write_file_atomically(path, std::string(bytes.begin(), bytes.end()));
  } else {
    write_lidar_bin(path, scan, bin_layout(format));
  }
}

}  // namespace liraco
