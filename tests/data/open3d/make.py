#!/usr/bin/env python3
"""Writes the Open3D fixtures of tests/dataset/test_open3d_files.cpp with Open3D itself.

A small scan as Open3D saves one: 240 points on a curved patch 0.2-0.35 m in front of a sensor
at the origin looking along -z, with normals and colours, saved by o3d.io.write_point_cloud as
PLY (binary and ASCII) and PCD (binary, ASCII and binary_compressed), as a PLY of points only,
and by the tensor API (o3d.t.io.write_point_cloud, colours as float red green blue, positions
float32 or float64). expected.txt holds what was given to Open3D: x y z nx ny nz (float64, 17 digits) and the
colour as 0-255 integers (Open3D takes colours as 0-1 floats; each is given as (k + 0.25) / 255,
so a writer that rounds and one that truncates both store k).

Run from anywhere with Debian's Open3D (apt-get install python3-open3d; 0.16.1 on Debian 12):
    /usr/bin/python3 tests/data/open3d/make.py
It writes into its own folder and checks each file by reading it back with Open3D.
"""
import math
import os

import numpy as np
import open3d as o3d

HERE = os.path.dirname(os.path.abspath(__file__))


def patch():
    points, normals, colours = [], [], []
    for v in range(15):
        for u in range(16):
            x = -0.045 + 0.006 * u + 1e-9 * math.sin(u + 7 * v)  # not exactly a float
            y = -0.04 + 0.0057 * v
            z = -(0.22 + 0.05 * math.cos(3 * x) + 0.4 * y * y + 0.3 * (x + 0.045))
            n = np.array([0.3 * x, 0.8 * y, 1.0])
            points.append((x, y, z))
            normals.append(n / np.linalg.norm(n))
            colours.append(((15 * u + 3) % 255, (17 * v + 40) % 255, (7 * u * v + 11) % 255))
    return np.array(points), np.array(normals), np.array(colours, dtype=int)  # 0-254: (k + 0.25) / 255 < 1


def main():
    points, normals, colours = patch()
    cloud = o3d.geometry.PointCloud()
    cloud.points = o3d.utility.Vector3dVector(points)
    cloud.normals = o3d.utility.Vector3dVector(normals)
    cloud.colors = o3d.utility.Vector3dVector((colours + 0.25) / 255.0)
    bare = o3d.geometry.PointCloud()
    bare.points = o3d.utility.Vector3dVector(points)
    files = {
        "scan_binary.ply": (cloud, dict(write_ascii=False)),
        "scan_ascii.ply": (cloud, dict(write_ascii=True)),
        "scan_binary.pcd": (cloud, dict(write_ascii=False)),
        "scan_ascii.pcd": (cloud, dict(write_ascii=True)),
        "scan_compressed.pcd": (cloud, dict(write_ascii=False, compressed=True)),
        "points_only.ply": (bare, dict(write_ascii=False)),
    }
    # The tensor API (o3d.t) writes colours of float type as float red green blue (0-1).
    tensor = {}
    for dtype in (o3d.core.float32, o3d.core.float64):
        t = o3d.t.geometry.PointCloud()
        t.point.positions = o3d.core.Tensor(points, dtype)
        t.point.normals = o3d.core.Tensor(normals, dtype)
        t.point.colors = o3d.core.Tensor((colours + 0.25) / 255.0, o3d.core.float32)
        tensor[dtype] = t
    tensor_files = {
        "tensor_float_colour.ply": (tensor[o3d.core.float32], dict(write_ascii=False)),
        "tensor_float_colour_ascii.ply": (tensor[o3d.core.float32], dict(write_ascii=True)),
        "tensor_double_float_colour.ply": (tensor[o3d.core.float64], dict(write_ascii=False)),
    }
    for name, (c, options) in tensor_files.items():
        path = os.path.join(HERE, name)
        assert o3d.t.io.write_point_cloud(path, c, **options), path
    files.update(tensor_files)
    for name, (c, options) in files.items():
        path = os.path.join(HERE, name)
        if name not in tensor_files:
            assert o3d.io.write_point_cloud(path, c, **options), path
        if name in tensor_files:
            # Open3D's legacy reader takes float colours for 0-255 (255 times too dark): read
            # these back as the tensor API wrote them.
            back = o3d.t.io.read_point_cloud(path)
            back_points, back_colours = back.point.positions.numpy(), back.point.colors.numpy()
        else:
            back = o3d.io.read_point_cloud(path)
            back_points, back_colours = np.asarray(back.points), np.asarray(back.colors)
        assert len(back_points) == len(points), name
        assert np.allclose(back_points, points, atol=1e-6), name
        if name in tensor_files or c.has_colors():
            assert (np.rint(back_colours * 255).astype(int) == colours).all(), name
    with open(os.path.join(HERE, "expected.txt"), "w") as out:
        out.write("# x y z nx ny nz (float64, as given to Open3D) r g b (0-255)\n")
        for p, n, c in zip(points, normals, colours):
            out.write(" ".join("%.17g" % a for a in (*p, *n)) + " %d %d %d\n" % tuple(c))
    print("open3d", o3d.__version__, ":", ", ".join(files), "and expected.txt in", HERE)


if __name__ == "__main__":
    main()
