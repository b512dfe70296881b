"""The catkin package installs what it ships: every script, every rostest, every launch file's nodes."""
import re
import xml.etree.ElementTree as ET
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def test_every_script_is_installed_with_catkin_install_python_and_uses_debian_python():
    cmake = (REPO / "CMakeLists.txt").read_text()
    block = re.search(r"catkin_install_python\(PROGRAMS(.*?)DESTINATION", cmake, re.S).group(1).split()
    scripts = sorted(f"scripts/{p.name}" for p in (REPO / "scripts").iterdir() if p.is_file())
    assert sorted(block) == scripts
    for script in scripts:
        path = REPO / script
        assert path.read_text().startswith("#!/usr/bin/python3\n"), script
        assert path.stat().st_mode & 0o111, f"{script} is not executable"


def test_package_xml_is_format_3_with_the_licence_and_test_dependencies():
    root = ET.parse(REPO / "package.xml").getroot()
    assert root.get("format") == "3"
    assert root.findtext("name") == "minitask5" and root.findtext("license") == "BSD-3-Clause"
    tests = {e.text for e in root.findall("test_depend")}
    assert {"rostest", "python3-pytest"} <= tests


def test_launch_files_only_start_nodes_that_exist():
    scripts = {p.name for p in (REPO / "scripts").iterdir()}
    for launch in list((REPO / "launch").glob("*.launch")) + list((REPO / "test" / "rostest").glob("*.test")):
        for node in ET.parse(launch).getroot().iter("node"):
            if node.get("pkg") == "minitask5":
                assert node.get("type") in scripts, f"{launch.name}: no script {node.get('type')}"
