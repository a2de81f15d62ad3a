"""Property: whatever YAML comes in, validation returns a tree or errors; it never raises."""

from __future__ import annotations

import tempfile
from pathlib import Path

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cutpour.language.compiler import TreeLibrary, compile_tree
from cutpour.files.diagnostics import InputErrors
from cutpour.files.yamlsource import load_yaml_text

HERE = Path(__file__).parent
REAL_TREES = sorted((HERE / "trees").glob("*.yaml"))
WORDS = ["sequence", "fallback", "retry", "wait", "set", "check", "for_each", "recover", "timeout", "children",
         "child", "recovery", "seconds", "attempts", "items", "as", "name", "root", "params", "subtree", "tree",
         "with", "$seconds", "{items}", "pause_then_succeed", "required", "default"]

scalars = st.one_of(st.none(), st.booleans(), st.integers(-5, 5), st.floats(allow_nan=True, allow_infinity=True),
                    st.sampled_from(WORDS), st.text(max_size=8))
documents = st.recursive(scalars, lambda inner: st.one_of(
    st.lists(inner, max_size=4),
    st.dictionaries(st.sampled_from(WORDS), inner, max_size=4),
), max_leaves=25)


def _check(text: str, folder: Path) -> None:
    path = folder / "fuzz.yaml"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    try:
        tree = compile_tree(path, library=TreeLibrary([folder, HERE / "trees"]), placeholders=True)
    except InputErrors as errors:
        assert errors.diagnostics and all(str(d) for d in errors.diagnostics)
    else:
        assert tree.root is not None


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(documents)
def test_random_documents_never_raise(document: object) -> None:
    with tempfile.TemporaryDirectory() as folder:
        _check(yaml.safe_dump({"name": "fuzz", "root": document}), Path(folder))
        _check(yaml.safe_dump(document), Path(folder))


@st.composite
def mutated_trees(draw: st.DrawFn) -> str:
    text = draw(st.sampled_from(REAL_TREES)).read_text()
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["delete", "insert", "replace", "swap_word"]))
        at = draw(st.integers(0, max(len(text) - 1, 0)))
        if kind == "delete":
            text = text[:at] + text[at + draw(st.integers(1, 10)):]
        elif kind == "insert":
            text = text[:at] + draw(st.sampled_from(["{", "}", "[", "- ", ": ", "\n", "&a ", "*a", "!!", "\t", "$x"])) \
                + text[at:]
        elif kind == "replace":
            text = text[:at] + draw(st.text(max_size=3)) + text[at + 1:]
        else:
            word = draw(st.sampled_from(WORDS))
            text = text.replace(draw(st.sampled_from(WORDS)), word, 1)
    return text


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated_trees())
def test_mutated_real_trees_never_raise(text: str) -> None:
    with tempfile.TemporaryDirectory() as folder:
        _check(text, Path(folder))


def test_the_loader_accepts_what_it_should() -> None:
    assert load_yaml_text("a: [1, 2.5, true, null, x]") == {"a": [1, 2.5, True, None, "x"]}
