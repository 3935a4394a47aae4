#!/usr/bin/env python3
"""scripts/get-dataset against a local HTTP server (127.0.0.1, no network): small archives made
from gleanmer-scene exports, served with byte ranges; a download cut short, a partial file left
by an earlier run, a wrong checksum, a missing file and an archive without the layout.

Usage: get_dataset_test.py SCRIPT GLEANMER_SCENE WORKDIR
"""

import hashlib
import http.server
import io
import os
import re
import shutil
import subprocess
import sys
import tarfile
import threading
import unittest
import zipfile

SCRIPT, SCENE, WORK = sys.argv[1:4]


class Handler(http.server.BaseHTTPRequestHandler):
    """Serves FILES (path -> bytes) with Range support; CUT (path -> bytes sent) cuts the next
    responses for a path short (the connection closes after that many body bytes)."""

    files = {}
    cut = {}      # path -> body bytes sent before the connection drops
    cut_times = {}  # path -> how many responses to cut (absent: all)
    ranges = []   # Range headers seen

    def log_message(self, *args):
        pass

    def do_GET(self):
        data = self.files.get(self.path)
        if data is None:
            self.send_error(404)
            return
        start = 0
        rng = self.headers.get("Range")
        if rng:
            self.ranges.append(rng)
            m = re.match(r"bytes=(\d+)-$", rng)
            start = int(m.group(1)) if m else 0
            if start >= len(data):
                self.send_response(416)
                self.send_header("Content-Range", "bytes */%d" % len(data))
                self.end_headers()
                return
            self.send_response(206)
            self.send_header("Content-Range", "bytes %d-%d/%d" % (start, len(data) - 1, len(data)))
        else:
            self.send_response(200)
        body = data[start:]
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Accept-Ranges", "bytes")
        self.end_headers()
        if self.path in self.cut and self.cut_times.get(self.path, 1) > 0:
            if self.path in self.cut_times:
                self.cut_times[self.path] -= 1
            self.wfile.write(body[: self.cut[self.path]])
            self.wfile.flush()
            self.close_connection = True
            return
        self.wfile.write(body)


def export(fmt, out):
    subprocess.run([SCENE, "export", "--scenario", "room", "--frames", "2", "--format", fmt,
                    "--out", out], check=True, stdout=subprocess.DEVNULL)


def tgz_of(folder, arcname):
    buf = io.BytesIO()
    with tarfile.open(fileobj=buf, mode="w:gz") as t:
        t.add(folder, arcname=arcname)
    return buf.getvalue()


def zip_of(folder, prefix):
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as z:
        for root, _, names in os.walk(folder):
            for n in sorted(names):
                p = os.path.join(root, n)
                z.write(p, os.path.join(prefix, os.path.relpath(p, folder)))
    return buf.getvalue()


def sha(data):
    return hashlib.sha256(data).hexdigest()


class GetDataset(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        shutil.rmtree(WORK, ignore_errors=True)
        os.makedirs(WORK)
        export("tum", os.path.join(WORK, "src", "tum"))
        export("tartanair", os.path.join(WORK, "src", "tartanair"))
        cls.tgz = tgz_of(os.path.join(WORK, "src", "tum"), "rgbd_dataset_freiburg1_room")
        cls.zip = zip_of(os.path.join(WORK, "src", "tartanair"), "soulcity/Easy/P000")
        os.remove(os.path.join(WORK, "src", "tartanair", "pose_left.txt"))
        cls.zip_no_pose = zip_of(os.path.join(WORK, "src", "tartanair"), "gascola/Easy/P001")
        Handler.files = {
            "/rgbd_dataset_freiburg1_room.tgz": cls.tgz,
            "/soulcity/Easy/depth_left.zip": cls.zip,
            "/gascola/Easy/depth_left.zip": cls.zip_no_pose,
        }
        cls.server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        threading.Thread(target=cls.server.serve_forever, daemon=True).start()
        cls.base = "http://127.0.0.1:%d" % cls.server.server_address[1]

    @classmethod
    def tearDownClass(cls):
        cls.server.shutdown()

    def setUp(self):
        Handler.cut = {}
        Handler.cut_times = {}
        Handler.ranges = []
        self.dest = os.path.join(WORK, self.id().split(".")[-1])
        shutil.rmtree(self.dest, ignore_errors=True)

    def run_script(self, *args, attempts=3):
        env = dict(os.environ, GLEANMER_DATASET_URL=self.base,
                   GLEANMER_DATASET_ATTEMPTS=str(attempts))
        return subprocess.run([SCRIPT, *args, "--dest", self.dest], env=env, capture_output=True,
                              text=True, timeout=120)

    def assert_error_line(self, r, needle):
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        errors = [l for l in r.stderr.splitlines() if l.startswith("get-dataset: error: ")]
        self.assertEqual(len(errors), 1, r.stderr)
        self.assertIn(needle, errors[0])

    def test_tum_download_verified_unpacked_and_readable(self):
        r = self.run_script("tum-fr1-room", "--sha256", sha(self.tgz))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("SHA-256 verified (%s)" % sha(self.tgz), r.stderr)
        seq = os.path.join(self.dest, "tum-fr1-room", "rgbd_dataset_freiburg1_room")
        self.assertIn("--tum " + seq, r.stdout)
        for f in ("depth.txt", "rgb.txt", "groundtruth.txt", "associations.txt"):
            self.assertTrue(os.path.isfile(os.path.join(seq, f)), f)
        self.assertFalse(os.path.exists(os.path.join(self.dest, "downloads",
                                                     "tum-fr1-room.tgz.part")))
        info = subprocess.run([SCENE, "info", "--tum", seq, "--json"], capture_output=True,
                              text=True)
        self.assertEqual(info.returncode, 0, info.stderr)
        self.assertIn('"frames": 2', info.stdout)
        # A second run finds the archive, verifies it again and downloads nothing.
        r = self.run_script("tum-fr1-room", "--sha256", sha(self.tgz))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotIn("downloading", r.stderr)

    def test_without_a_known_checksum_it_says_not_verified_and_prints_it(self):
        r = self.run_script("tum-fr1-room")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("NOT VERIFIED", r.stderr)
        self.assertIn("sha256 " + sha(self.tgz), r.stderr)

    def test_a_download_cut_short_is_resumed_to_the_right_checksum(self):
        Handler.cut = {"/rgbd_dataset_freiburg1_room.tgz": len(self.tgz) // 2}
        Handler.cut_times = {"/rgbd_dataset_freiburg1_room.tgz": 1}
        r = self.run_script("tum-fr1-room", "--sha256", sha(self.tgz))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("attempt 1 failed (curl exit 18: ", r.stderr)
        self.assertIn("resuming", r.stderr)
        self.assertEqual(Handler.ranges, ["bytes=%d-" % (len(self.tgz) // 2)])
        self.assertIn("SHA-256 verified", r.stderr)

    def test_a_partial_file_of_an_earlier_run_is_resumed(self):
        os.makedirs(os.path.join(self.dest, "downloads"))
        with open(os.path.join(self.dest, "downloads", "tum-fr1-room.tgz.part"), "wb") as f:
            f.write(self.tgz[:1000])
        r = self.run_script("tum-fr1-room", "--sha256", sha(self.tgz))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("resuming %s/rgbd_dataset_freiburg1_room.tgz at 1000 bytes" % self.base,
                      r.stderr)
        self.assertEqual(Handler.ranges, ["bytes=1000-"])
        self.assertIn("SHA-256 verified", r.stderr)

    def test_a_download_that_keeps_failing_keeps_the_partial_file_for_the_next_run(self):
        Handler.cut = {"/rgbd_dataset_freiburg1_room.tgz": 700}
        r = self.run_script("tum-fr1-room", "--sha256", sha(self.tgz), attempts=2)
        self.assert_error_line(r, "incomplete after 2 attempts")
        part = os.path.join(self.dest, "downloads", "tum-fr1-room.tgz.part")
        self.assertEqual(os.path.getsize(part), 1400)
        Handler.cut = {}
        r = self.run_script("tum-fr1-room", "--sha256", sha(self.tgz))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("at 1400 bytes", r.stderr)
        self.assertIn("SHA-256 verified", r.stderr)

    def test_a_wrong_checksum_fails_and_removes_the_archive(self):
        wrong = "0" * 64
        r = self.run_script("tum-fr1-room", "--sha256", wrong)
        self.assert_error_line(r, "SHA-256 of the download is %s, expected %s" % (sha(self.tgz),
                                                                                  wrong))
        self.assertFalse(os.path.exists(os.path.join(self.dest, "downloads", "tum-fr1-room.tgz")))
        self.assertFalse(os.path.exists(os.path.join(self.dest, "tum-fr1-room")))

    def test_tartanair_trajectories_are_listed_for_the_reader(self):
        r = self.run_script("tartanair-soulcity", "--sha256", sha(self.zip))
        self.assertEqual(r.returncode, 0, r.stderr)
        seq = os.path.join(self.dest, "tartanair-soulcity", "soulcity", "Easy", "P000")
        self.assertIn("--tartanair " + seq, r.stdout)
        info = subprocess.run([SCENE, "info", "--tartanair", seq, "--json"], capture_output=True,
                              text=True)
        self.assertEqual(info.returncode, 0, info.stderr)
        self.assertIn('"frames": 2', info.stdout)

    def test_an_archive_without_the_layout_fails_naming_what_is_missing(self):
        r = self.run_script("tartanair-gascola", "--sha256", sha(self.zip_no_pose))
        self.assert_error_line(r, "gascola/Easy/P001) have depth_left/ but no pose_left.txt")

    def test_a_missing_file_and_bad_arguments(self):
        del Handler.files["/soulcity/Easy/depth_left.zip"]
        try:
            r = self.run_script("tartanair-soulcity")
        finally:
            Handler.files["/soulcity/Easy/depth_left.zip"] = self.zip
        self.assert_error_line(r, "download of %s/soulcity/Easy/depth_left.zip failed" % self.base)
        r = self.run_script("no-such-set")
        self.assertEqual(r.returncode, 2)
        self.assertIn("unknown dataset 'no-such-set' (known: tum-fr1-room,", r.stderr)
        r = self.run_script("tum-fr1-room", "--sha256", "abc")
        self.assertEqual(r.returncode, 2)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
