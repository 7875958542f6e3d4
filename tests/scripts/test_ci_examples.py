"""docs/examples' CI files (docs/ci.md) parse as YAML, run `modelseg check` with flags the program
has, and do what docs/ci.md says: publish the JUnit file, keep results/check, use the caches."""
import os
import re
import shlex
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
EXAMPLES = os.path.join(ROOT, "docs", "examples")

try:
    import yaml
except ImportError:  # python3-yaml (scripts/setup.sh installs it)
    yaml = None


def read(*parts):
    with open(os.path.join(ROOT, *parts)) as f:
        return f.read()


def subcommand_flags(name):
    """The flags a sub-command registers: its cmd_<name>.cpp and the option headers it includes."""
    source = read("src", "apps", "cmd_%s.cpp" % name)
    for header in re.findall(r'#include "apps/(\w+\.hpp)"', source):
        source += read("src", "apps", header)
    return set(re.findall(r'add_(?:option|flag)\(\s*"(--[\w-]+)"', source))


def modelseg_commands(lines):
    """Every `build/modelseg SUB ...` command in shell lines, as (sub-command, [words])."""
    out = []
    for line in lines:
        for command in re.split(r"&&|;|\|\|", line):
            words = shlex.split(command.replace("\n", " "))
            for i, w in enumerate(words):
                if w.endswith("build/modelseg"):
                    out.append((words[i + 1], words[i + 2:]))
    return out


def folded_modelseg_lines(text):
    """Without a YAML parser: each `build/modelseg` command with the indented lines that follow it
    (a folded `>` block), joined into one line."""
    out, lines = [], text.split("\n")
    for i, line in enumerate(lines):
        if "build/modelseg" not in line:
            continue
        indent = len(line) - len(line.lstrip())
        command = [line.strip().lstrip("- ").strip()]
        for more in lines[i + 1:]:
            if not more.strip() or len(more) - len(more.lstrip()) != indent:
                break
            command.append(more.strip())
        out.append(" ".join(command))
    return out


class CiExampleCommands(unittest.TestCase):
    """Runs without PyYAML too: the commands the files run exist, with those flags."""

    def test_commands_and_flags_exist(self):
        for name in ("github-actions.yml", "gitlab-ci.yml"):
            commands = modelseg_commands(folded_modelseg_lines(read("docs", "examples", name)))
            self.assertTrue(any(sub == "check" for sub, _ in commands), name)
            for sub, words in commands:
                flags = subcommand_flags(sub)
                for w in words:
                    if w.startswith("--"):
                        self.assertIn(w.split("=")[0], flags, "%s: modelseg %s has no flag %s" % (name, sub, w))


class CiExamples(unittest.TestCase):
    def setUp(self):
        if yaml is None:
            self.skipTest("PyYAML is not installed (apt-get install python3-yaml)")

    def check_commands(self, lines):
        commands = modelseg_commands(lines)
        self.assertTrue(any(sub == "check" for sub, _ in commands), "no `build/modelseg check` in %s" % lines)
        for sub, words in commands:
            self.assertTrue(os.path.exists(os.path.join(ROOT, "src", "apps", "cmd_%s.cpp" % sub)),
                            "modelseg has no sub-command %r" % sub)
            flags = subcommand_flags(sub)
            for w in words:
                if w.startswith("--"):
                    self.assertIn(w.split("=")[0], flags, "modelseg %s has no flag %s" % (sub, w))
        return commands

    def test_github_actions(self):
        doc = yaml.safe_load(read("docs", "examples", "github-actions.yml"))
        steps = doc["jobs"]["check"]["steps"]
        runs = [s["run"] for s in steps if "run" in s]
        self.assertIn("scripts/setup.sh", runs)
        self.check_commands(runs)
        uses = {s.get("uses", "").split("@")[0]: s for s in steps}
        cached = [s["with"]["path"] for s in steps if s.get("uses", "").startswith("actions/cache@")]
        self.assertIn(".ccache", cached)
        self.assertIn(".cache/modelseg", cached)
        self.assertEqual(uses["mikepenz/action-junit-report"]["with"]["report_paths"], "results/check/junit.xml")
        self.assertEqual(uses["actions/upload-artifact"]["with"]["path"], "results/check")
        self.assertTrue(any("GITHUB_STEP_SUMMARY" in r and "summary.md" in r for r in runs))
        for s in steps[steps.index(next(s for s in steps if "modelseg check" in s.get("run", ""))) + 1:]:
            self.assertEqual(s.get("if"), "always()", "the reports are published when the check fails too")

    def test_gitlab_ci(self):
        doc = yaml.safe_load(read("docs", "examples", "gitlab-ci.yml"))
        job = doc["modelseg-check"]
        self.assertIn("scripts/setup.sh", job["before_script"])
        self.check_commands(job["script"])
        self.assertEqual(job["artifacts"]["reports"]["junit"], "results/check/junit.xml")
        self.assertEqual(job["artifacts"]["when"], "always")
        self.assertIn("results/check", job["artifacts"]["paths"])
        cached = [p for c in job["cache"] for p in c["paths"]]
        self.assertEqual(sorted(cached), [".cache/modelseg", ".ccache"])

    def test_the_reports_flags_are_the_same_in_both(self):
        gh = modelseg_commands([s["run"] for s in yaml.safe_load(read("docs", "examples", "github-actions.yml"))
                                ["jobs"]["check"]["steps"] if "run" in s])
        gl = modelseg_commands(yaml.safe_load(read("docs", "examples", "gitlab-ci.yml"))["modelseg-check"]["script"])
        self.assertEqual(gh, gl)


if __name__ == "__main__":
    unittest.main()
