"""README.md's results tables are scripts/readme_results.py's output for results/reference: the
README shows the committed reference's numbers, never older ones."""
import importlib.util
import json
import os
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
_spec = importlib.util.spec_from_file_location("readme_results", os.path.join(ROOT, "scripts", "readme_results.py"))
readme_results = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(readme_results)
PAPER = os.path.join(ROOT, "..", "shared", "paper", "paper_results.json")


class ReadmeResults(unittest.TestCase):
    def test_readme_holds_the_reference_tables(self):
        if not os.path.exists(PAPER):
            self.skipTest("the paper's numbers (../shared/paper/paper_results.json) are not here")
        with open(os.path.join(ROOT, "results", "reference", "results.json")) as f:
            results = json.load(f)
        with open(PAPER) as f:
            paper = json.load(f)
        with open(os.path.join(ROOT, "README.md")) as f:
            readme = f.read()
        tables = readme_results.tables(results, paper)
        self.assertIn(tables, readme, "README.md's results tables are stale: run scripts/readme_results.py")

    def test_a_changed_rate_changes_the_tables(self):
        with open(os.path.join(ROOT, "results", "reference", "results.json")) as f:
            results = json.load(f)
        before = readme_results.tables(results, {})
        results["recognition_rate"]["point-based"]["shaft"]["all"] += 1.0
        self.assertNotEqual(before, readme_results.tables(results, {}))


if __name__ == "__main__":
    unittest.main()
