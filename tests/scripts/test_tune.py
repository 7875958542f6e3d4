"""Unit tests of scripts/tune.py's search logic (the tuning study, issue 11): no sweep is run."""
import importlib.util
import os
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
_spec = importlib.util.spec_from_file_location(
    "tune", os.path.join(HERE, "..", "..", "scripts", "tune.py"))
tune = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(tune)


def descriptor_setting(radius, spacing):
    """A stage-1 setting: the support radius, and one keypoint spacing at three keys (tied)."""
    return {"library": {"descriptor": {"support_radius": radius}, "keypoint_spacing": spacing},
            "point_based": {"scene": {"keypoint_spacing": spacing}}}


GRID = {"settings": [descriptor_setting(r, k) for r in (0.025, 0.03, 0.035)
                     for k in (0.004, 0.005, 0.006)]}


def axes(settings):
    return sorted((s["library"]["descriptor"]["support_radius"], s["library"]["keypoint_spacing"])
                  for s in settings)


class EdgeExtension(unittest.TestCase):
    def test_a_choice_inside_the_grid_is_not_extended(self):
        self.assertEqual(tune.edge_extension(GRID, descriptor_setting(0.03, 0.005)), [])

    def test_a_choice_on_one_edge_adds_one_value_on_that_axis(self):
        ext = tune.edge_extension(GRID, descriptor_setting(0.03, 0.004))
        self.assertEqual(axes(ext), [(0.025, 0.003), (0.03, 0.003), (0.035, 0.003)])

    def test_a_corner_widens_both_axes_and_keeps_tied_keys_equal(self):
        ext = tune.edge_extension(GRID, descriptor_setting(0.035, 0.004))
        self.assertEqual(len(ext), 16 - 9)
        self.assertIn((0.04, 0.003), axes(ext))
        self.assertIn((0.04, 0.006), axes(ext))
        for s in ext:
            self.assertEqual(s["library"]["keypoint_spacing"],
                             s["point_based"]["scene"]["keypoint_spacing"])

    def test_the_upper_edge_steps_by_the_gap_there(self):
        grid = {"settings": [{"a": v} for v in (1, 2, 4)]}
        self.assertEqual(tune.edge_extension(grid, {"a": 4}), [{"a": 6}])
        self.assertEqual(tune.edge_extension(grid, {"a": 1}), [{"a": 0}])


class Choice(unittest.TestCase):
    def test_half_step_is_half_the_smallest_gap(self):
        self.assertAlmostEqual(tune.half_step(GRID, "library.descriptor.support_radius"), 0.0025)

    def test_the_best_rate_within_the_budget_wins_and_ties_go_to_the_faster(self):
        cands = [{"rate": 70.0, "median_cpu_s": tune.BUDGET_CPU_S + 0.01},
                 {"rate": 60.0, "median_cpu_s": 3.0},
                 {"rate": 60.0, "median_cpu_s": 2.0},
                 {"rate": None, "median_cpu_s": 1.0}]
        self.assertIs(tune.choose(cands), cands[2])

    def test_merge_is_recursive_and_leaves_its_inputs(self):
        a = {"x": {"y": 1, "z": 2}}
        self.assertEqual(tune.merge(a, {"x": {"y": 3}}), {"x": {"y": 3, "z": 2}})
        self.assertEqual(a, {"x": {"y": 1, "z": 2}})


if __name__ == "__main__":
    unittest.main()
