#!/usr/bin/env python3
"""The workspace's .rosinstall is valid rosinstall YAML and names folders that exist."""
import os
import unittest

import rostest
import yaml

WS = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
# Entry types rosinstall/wstool accept.
TYPES = {"git", "svn", "hg", "bzr", "tar", "other", "setup-file"}


class RosinstallTest(unittest.TestCase):
    def test_valid(self):
        with open(os.path.join(WS, ".rosinstall")) as f:
            entries = yaml.safe_load(f)
        self.assertIsInstance(entries, list)
        self.assertGreater(len(entries), 0)
        for entry in entries:
            self.assertIsInstance(entry, dict)
            self.assertEqual(len(entry), 1, entry)
            kind, spec = next(iter(entry.items()))
            self.assertIn(kind, TYPES)
            self.assertIn("local-name", spec)
            if kind in ("git", "svn", "hg", "bzr", "tar"):
                self.assertIn("uri", spec)
            if kind == "other":
                self.assertTrue(os.path.isdir(os.path.join(WS, spec["local-name"])), spec)


if __name__ == "__main__":
    rostest.rosrun("quadruped_bringup", "rosinstall_is_valid", RosinstallTest)
