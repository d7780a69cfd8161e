"""Plays a RealSense .bag with librealsense (pyrealsense2) and writes what it delivers.

usage: playback.py BAG OUTDIR

OUTDIR/streams.json: the device's sensors, each stream's intrinsics, the depth scale, the
depth -> colour extrinsics and every frameset's frame numbers; OUTDIR/NNNNNN.depth and
NNNNNN.colour: each frameset's raw pixels (depth as little-endian u16, colour as RGB8).
"""

import json
import os
import sys

import pyrealsense2 as rs


def intrinsics(profile):
    k = profile.as_video_stream_profile().get_intrinsics()
    return {
        "width": k.width,
        "height": k.height,
        "fx": k.fx,
        "fy": k.fy,
        "ppx": k.ppx,
        "ppy": k.ppy,
        "model": str(k.model),
        "coeffs": list(k.coeffs),
    }


def main(bag, out):
    os.makedirs(out, exist_ok=True)
    config = rs.config()
    config.enable_device_from_file(bag, repeat_playback=False)
    pipeline = rs.pipeline()
    profile = pipeline.start(config)
    device = profile.get_device()
    device.as_playback().set_real_time(False)
    depth = profile.get_stream(rs.stream.depth)
    colour = profile.get_stream(rs.stream.color)
    extrinsics = depth.get_extrinsics_to(colour)
    report = {
        "sensors": [s.get_info(rs.camera_info.name) for s in device.query_sensors()],
        "depth_scale": device.first_depth_sensor().get_depth_scale(),
        "depth": intrinsics(depth),
        "colour": intrinsics(colour),
        "depth_fps": depth.fps(),
        "rotation": list(extrinsics.rotation),
        "translation": list(extrinsics.translation),
        "framesets": [],
    }
    index = 0
    while True:
        ok, frames = pipeline.try_wait_for_frames(2000)
        if not ok:
            break
        d, c = frames.get_depth_frame(), frames.get_color_frame()
        if not d or not c:
            continue
        with open(os.path.join(out, "%06d.depth" % index), "wb") as f:
            f.write(bytes(memoryview(d.get_data())))
        with open(os.path.join(out, "%06d.colour" % index), "wb") as f:
            f.write(bytes(memoryview(c.get_data())))
        report["framesets"].append([d.get_frame_number(), c.get_frame_number()])
        index += 1
    pipeline.stop()
    with open(os.path.join(out, "streams.json"), "w") as f:
        json.dump(report, f, indent=1)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
