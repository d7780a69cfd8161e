"""Records tests/data/sdk-2.56.5.bag with the RealSense SDK's own recorder (pyrealsense2
2.56.5; from 2.59 the recorder writes ROS2 .db3 only) from a software device laid out as a
D400 camera records: depth (Z16, 640x480, 1 mm units) on a "Stereo Module", colour (RGB8,
1280x720, another lens and an offset) on an "RGB Camera", LZ4 chunks.

Frame i: depth 1000 + 10 i counts everywhere, colour (40 i, 255 - 40 i, 100) everywhere.

usage: python record_sdk.py OUT.bag   (in a venv with pyrealsense2==2.56.5.9235 and numpy)
"""

import sys
import time

import numpy as np
import pyrealsense2 as rs

W, H, CW, CH, FRAMES = 640, 480, 1280, 720, 5


def intrinsics(width, height, fx, fy, ppx, ppy, model, coeffs):
    k = rs.intrinsics()
    k.width, k.height, k.fx, k.fy, k.ppx, k.ppy = width, height, fx, fy, ppx, ppy
    k.model, k.coeffs = model, coeffs
    return k


def stream(kind, uid, width, height, bpp, fmt, k):
    s = rs.video_stream()
    s.type, s.index, s.uid, s.width, s.height = kind, 0, uid, width, height
    s.fps, s.bpp, s.fmt, s.intrinsics = 30, bpp, fmt, k
    return s


def main(out):
    device = rs.software_device()
    depth_sensor = device.add_sensor("Stereo Module")
    colour_sensor = device.add_sensor("RGB Camera")
    depth_k = intrinsics(W, H, 380.5, 381.25, 320.1, 240.2, rs.distortion.brown_conrady, [0.0] * 5)
    colour_k = intrinsics(CW, CH, 900.0, 901.0, 640.5, 360.5,
                          rs.distortion.inverse_brown_conrady, [0.0] * 5)
    depth = depth_sensor.add_video_stream(stream(rs.stream.depth, 1, W, H, 2, rs.format.z16, depth_k), True)
    colour = colour_sensor.add_video_stream(stream(rs.stream.color, 2, CW, CH, 3, rs.format.rgb8, colour_k), True)
    depth_sensor.add_read_only_option(rs.option.depth_units, 0.001)
    extrinsics = rs.extrinsics()
    extrinsics.rotation = [0.9998, 0.0174, 0.0, -0.0174, 0.9998, 0.0, 0.0, 0.0, 1.0]
    extrinsics.translation = [0.015, 0.0002, -0.0003]
    depth.register_extrinsics_to(colour, extrinsics)
    device.register_info(rs.camera_info.name, "salfd test device")
    device.register_info(rs.camera_info.serial_number, "123456789")
    recorder = rs.recorder(out, device)
    depth_sensor.open(depth)
    colour_sensor.open(colour)
    depth_sensor.start(lambda f: None)
    colour_sensor.start(lambda f: None)
    for i in range(FRAMES):
        t = 1000.0 + i * 33.333
        for sensor, profile, pixels, bpp, stride in [
            (depth_sensor, depth, np.full((H, W), 1000 + 10 * i, np.uint16), 2, 2 * W),
            (colour_sensor, colour, np.full((CH, CW, 3), (40 * i, 255 - 40 * i, 100), np.uint8), 3, 3 * CW),
        ]:
            f = rs.software_video_frame()
            f.pixels, f.bpp, f.stride, f.timestamp = pixels, bpp, stride, t
            f.domain, f.frame_number = rs.timestamp_domain.hardware_clock, i + 1
            f.profile = profile.as_video_stream_profile()
            sensor.on_video_frame(f)
        time.sleep(0.033)
    time.sleep(0.5)
    depth_sensor.stop()
    colour_sensor.stop()
    depth_sensor.close()
    colour_sensor.close()
    del recorder


if __name__ == "__main__":
    main(sys.argv[1])
