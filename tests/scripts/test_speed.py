"""benchmarks/speed/speed.py: the summary of a results folder (medians per scene, stage means) and
its report against a baseline, on a committed reference."""
import copy
import importlib.util
import os
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
_spec = importlib.util.spec_from_file_location("speed", os.path.join(ROOT, "benchmarks", "speed", "speed.py"))
speed = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(speed)


class Speed(unittest.TestCase):
    def setUp(self):
        self.now = speed.summarise(os.path.join(ROOT, "results", "reference-ci"))

    def test_summary_has_every_method_and_scene(self):
        self.assertEqual(sorted(self.now), ["model-free", "point-based", "ppf", "segment-based"])
        for method, s in self.now.items():
            self.assertEqual(s["scenes"], 4, method)
            self.assertGreater(s["cpu_s"], 0.0)
            # The median scene's total is at most the sum of the stages' means times the scenes.
            self.assertLessEqual(s["cpu_s"], sum(s["stages"].values()) * s["scenes"])

    def test_report_against_itself_is_one_and_a_halved_stage_shows(self):
        self.assertIn("1.00x wall, 1.00x CPU", speed.report(self.now, self.now))
        base = copy.deepcopy(self.now)
        s = base["segment-based"]
        s["cpu_s"] *= 2.0
        s["stages"]["grouping"] *= 2.0
        line = [l for l in speed.report(self.now, base).splitlines() if l.startswith("segment-based")][0]
        self.assertIn("0.50x CPU", line)
        self.assertIn("grouping %.2f -> %.2f" % (s["stages"]["grouping"], self.now["segment-based"]["stages"]["grouping"]), line)


if __name__ == "__main__":
    unittest.main()
