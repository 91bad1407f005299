"""scripts/module-cycles.py finds a cycle between sibling modules, through `use` paths of
either form, and passes an acyclic tree."""
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[1] / "module-cycles.py"


def run(tmp_path: Path, files: dict) -> subprocess.CompletedProcess:
    src = tmp_path / "src"
    for name, text in files.items():
        path = src / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return subprocess.run([sys.executable, str(SCRIPT), str(src)], capture_output=True, text=True)


def test_a_cycle_through_super_and_crate_paths_is_found(tmp_path):
    result = run(tmp_path, {
        "lib.rs": "pub mod planner;\n",
        "planner/mod.rs": "pub mod apf;\npub mod outcome;\n",
        "planner/apf/mod.rs": "use super::outcome::Outcome;\n",
        "planner/outcome.rs": "use crate::planner::apf::{ApfParams, Gain};\n",
    })
    assert result.returncode == 1
    assert "planner::apf <-> planner::outcome" in result.stdout


def test_a_longer_cycle_is_found(tmp_path):
    result = run(tmp_path, {
        "lib.rs": "pub mod a;\npub mod b;\npub mod c;\n",
        "a.rs": "use crate::b::X;\n",
        "b.rs": "use crate::c::Y;\n",
        "c.rs": "fn f() { crate::a::g(); }\n",
    })
    assert result.returncode == 1
    assert "a <-> b <-> c" in result.stdout


def test_layered_modules_and_comments_and_tests_pass(tmp_path):
    result = run(tmp_path, {
        "lib.rs": "pub mod low;\npub mod high;\n",
        "low.rs": "// crate::high::Thing is only named in a comment\n"
                  "#[cfg(test)]\nmod tests { use crate::high::Thing; }\n",
        "high.rs": "use crate::low::Base;\n",
    })
    assert result.returncode == 0, result.stdout
