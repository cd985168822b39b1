"""Writes a field-like ROS 1 bag with Debian's python3-rosbag, not with pccbf.

A robot stands at (0, ROBOT_Y_M) in `odom`, facing +x, its depth camera at the base origin,
0.3 m up, looking ahead (ZED2i topic names, 32FC1 metres, NaN = no return). A pedestrian, an upright
cylinder, walks along -y at a constant speed on the line x = --path-x-m, so that its closest
approach to the robot is when it crosses the robot's y, --closest-s seconds after the bag's first
message (the latched /tf_static). A wall stands 4 m ahead on a floor. Depth is rendered by
casting one ray per pixel against the cylinder, the wall and the floor.

Usage: crossing_pedestrian_bag.py TYPES.json OUT.bag [--closest-s S] [--seconds S]
TYPES.json maps each ROS type to its full message definition (what rosbag stores); Debian ships
no Python sensor_msgs, so the classes are generated from it by genpy.
"""

import argparse
import json
import math
import struct

import genpy
import genpy.dynamic
import rosbag

WIDTH_PX, HEIGHT_PX = 64, 36   # 640 x 360 scaled by 1/10.
FX_PX = 26.4                   # About 100 degrees across.
CAMERA_HEIGHT_M = 0.3
WALL_X_M = 4.0
WALL_HEIGHT_M = 2.5
RADIUS_M = 0.2
HEIGHT_M = 1.75
SPEED_MPS = 1.0
DEPTH_RATE_HZ = 15.0
ODOM_RATE_HZ = 30.0
EPOCH_S = 1700000000
# Off the map's voxel grid's mirror line y = 0, so that no two voxels are equally near the robot.
ROBOT_Y_M = 0.03
OPTICAL = "zed2i_left_camera_optical_frame"
PREFIX = "/zed2i/zed_node/"


def ray_depth(d_w, centre_y_m, path_x_m):
    """Depth (the ray's optical z, equal to its parameter t) of the first hit, or NaN.
    d_w is the ray's direction in the robot's frame and centre_y_m the pedestrian's y there."""
    best = math.inf
    # The cylinder x^2 + y^2 = r^2 about (path_x, centre_y), between the floor and its height.
    ox, oy = -path_x_m, -centre_y_m
    a = d_w[0] ** 2 + d_w[1] ** 2
    b = 2 * (ox * d_w[0] + oy * d_w[1])
    c = ox * ox + oy * oy - RADIUS_M ** 2
    disc = b * b - 4 * a * c
    if a > 0 and disc >= 0:
        t = (-b - math.sqrt(disc)) / (2 * a)
        z = CAMERA_HEIGHT_M + t * d_w[2]
        if t > 0 and 0 <= z <= HEIGHT_M:
            best = t
    if d_w[2] < 0:
        best = min(best, -CAMERA_HEIGHT_M / d_w[2])  # The floor: its returns clear the space above it.
    if d_w[0] > 0:
        t = WALL_X_M / d_w[0]
        z = CAMERA_HEIGHT_M + t * d_w[2]
        if 0 <= z <= WALL_HEIGHT_M:
            best = min(best, t)
    return best if math.isfinite(best) else math.nan


def depth_image(centre_y_m, path_x_m):
    values = []
    for v in range(HEIGHT_PX):
        for u in range(WIDTH_PX):
            # Optical ray (x right, y down, z ahead) in the robot's frame: x ahead, y left, z up.
            xc = (u + 0.5 - 0.5 * WIDTH_PX) / FX_PX
            yc = (v + 0.5 - 0.5 * HEIGHT_PX) / FX_PX
            values.append(ray_depth((1.0, -xc, -yc), centre_y_m, path_x_m))
    return struct.pack("<%df" % len(values), *values)


def stamp(t_s):
    ns = int(round(t_s * 1e9))
    return genpy.Time(EPOCH_S + ns // 1000000000, ns % 1000000000)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("types")
    parser.add_argument("out")
    parser.add_argument("--closest-s", type=float, default=3.0)
    parser.add_argument("--seconds", type=float, default=6.0)
    parser.add_argument("--path-x-m", type=float, default=0.7)
    args = parser.parse_args()

    classes = {}
    for name, definition in json.load(open(args.types)).items():
        classes.update(genpy.dynamic.generate_dynamic(name, definition))
    Image, CameraInfo = classes["sensor_msgs/Image"], classes["sensor_msgs/CameraInfo"]
    Odometry, TFMessage = classes["nav_msgs/Odometry"], classes["tf2_msgs/TFMessage"]
    Transform = classes["geometry_msgs/TransformStamped"]

    with rosbag.Bag(args.out, "w") as bag:
        # base_link -> optical frame: z ahead, x right, y down (REP 103), latched.
        edge = Transform()
        edge.header.stamp = stamp(0.0)
        edge.header.frame_id = "base_link"
        edge.child_frame_id = OPTICAL
        edge.transform.translation.z = CAMERA_HEIGHT_M
        edge.transform.rotation.x, edge.transform.rotation.y = -0.5, 0.5
        edge.transform.rotation.z, edge.transform.rotation.w = -0.5, 0.5
        statics = TFMessage(transforms=[edge])
        header = {"topic": "/tf_static", "type": statics._type, "md5sum": statics._md5sum,
                  "message_definition": statics._full_text, "latching": "1", "callerid": "/recorder"}
        bag.write("/tf_static", statics, stamp(0.0), connection_header=header)

        events = []
        for k in range(int(args.seconds * ODOM_RATE_HZ)):
            events.append((0.01 + k / ODOM_RATE_HZ, "odom"))
        for k in range(int(args.seconds * DEPTH_RATE_HZ)):
            events.append((0.02 + k / DEPTH_RATE_HZ, "depth"))
        for t_s, kind in sorted(events):
            if kind == "odom":
                odom = Odometry()
                odom.header.stamp = stamp(t_s)
                odom.header.frame_id = "odom"
                odom.child_frame_id = "base_link"
                odom.pose.pose.position.y = ROBOT_Y_M
                odom.pose.pose.orientation.w = 1.0
                bag.write(PREFIX + "odom", odom, stamp(t_s))
                continue
            # Exposed 20 ms before it is received, the pedestrian drawn where it was then.
            exposure_s = t_s - 0.02
            centre_y_m = SPEED_MPS * (args.closest_s - exposure_s)
            image = Image(height=HEIGHT_PX, width=WIDTH_PX, encoding="32FC1", is_bigendian=0,
                          step=4 * WIDTH_PX, data=depth_image(centre_y_m, args.path_x_m))
            image.header.stamp = stamp(exposure_s)
            image.header.frame_id = OPTICAL
            bag.write(PREFIX + "depth/depth_registered", image, stamp(t_s))
            info = CameraInfo(height=HEIGHT_PX, width=WIDTH_PX, distortion_model="plumb_bob", D=[0.0] * 5)
            info.header = image.header
            info.K = [FX_PX, 0, 0.5 * WIDTH_PX, 0, FX_PX, 0.5 * HEIGHT_PX, 0, 0, 1]
            info.R = [1, 0, 0, 0, 1, 0, 0, 0, 1]
            info.P = [FX_PX, 0, 0.5 * WIDTH_PX, 0, 0, FX_PX, 0.5 * HEIGHT_PX, 0, 0, 0, 1, 0]
            bag.write(PREFIX + "depth/camera_info", info, stamp(t_s))


if __name__ == "__main__":
    main()
