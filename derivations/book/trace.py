"""The trace: system requirement, sensor requirements, verifications, tests, results.

Every verification object of :mod:`derivations.book.requirements` links to
the pytest node IDs that check it (:data:`~derivations.book.requirements.TESTS`).
``make trace-tests`` runs exactly those tests (:func:`node_ids`) to JUnit XML
(:data:`JUNIT`) before the book is built; the traceability page holds one
sphinx-test-reports ``test-case`` object per node ID (:func:`myst_tests`),
which reads the test's result from that file when the page is read, so the
book shows the result of the run that built it. :func:`myst_matrix` writes
the matrix (need tables) and the diagram (``needflow``, drawn by Graphviz
when the book is built, nothing fetched).

The build's verdicts are sphinx-needs' own (``needs_warnings`` in
``_config.yml``): a requirement with no verification, a sensor requirement
with no parent, a requirement without a verification method, a verification
object with no test or one whose linked tests did not all pass (its
``test_result``, set by sphinx-needs' ``check_linked_values``), a test case
that did not pass; dead links are sphinx-needs' link check. With ``-W`` each
fails the build.

As a Sphinx extension (:func:`setup`, listed in ``_config.yml``): the
``test-case`` directive also records the JUnit file as a dependency of its
page, so a new test run re-reads the page (Sphinx re-reads a page whose
dependency is newer), and relative ``:file:`` paths are read from the book's
root.

``python -m derivations.book.trace --node-ids`` prints the node IDs, one a
line, for the Makefile.
"""
from __future__ import annotations

import sys

from . import requirements as RQ

#: the JUnit XML of ``make trace-tests``, relative to the repository root
JUNIT = "_build/junit/trace.xml"
#: pytest's JUnit test-suite name (its ``junit_suite_name`` default)
SUITE = "pytest"


def node_ids() -> list[str]:
    """Every pytest node ID a verification object links to, sorted, once each."""
    return sorted({t for tests in RQ.TESTS.values() for t in tests})


def junit_case(node_id: str) -> tuple[str, str]:
    """``(classname, name)`` of a pytest node ID in pytest's JUnit XML.

    ``tests/test_x.py::test_y[a]`` -> ``("tests.test_x", "test_y[a]")``;
    ``tests/test_x.py::TestC::test_y`` -> ``("tests.test_x.TestC", "test_y")``.
    """
    path, *names = node_id.split("::")
    if not path.endswith(".py") or not names:
        raise ValueError(f"not a pytest node ID of a test function: {node_id!r}")
    module = path[:-3].replace("/", ".")
    return ".".join([module, *names[:-1]]), names[-1]


def myst_tests(junit: str = JUNIT) -> str:
    """One ``test-case`` object per linked node ID, its result read from ``junit``."""
    lines = []
    for node in node_ids():
        classname, name = junit_case(node)
        lines += [
            f"```{{test-case}} {node}",
            f":id: {RQ.tc_id(node)}",
            ":status: traced",                 # its verdict is its result
            f":file: {junit}",
            f":suite: {SUITE}",
            f":case: {name}",
            f":classname: {classname}",
            "```",
            "",
        ]
    return "\n".join(lines)


def myst_matrix() -> str:
    """The traceability matrix (three need tables) and the needflow diagram."""
    return "\n".join([
        "```{needtable} Requirements: parent, method, verification",
        ":types: req",
        ":columns: id;title as \"Requirement\";refines as \"parent\";method;statistic;"
        "verifies_back as \"verified by\"",
        ":colwidths: 18,26,14,12,16,14",
        ":style: table",
        ":sort: id",
        "```",
        "",
        "```{needtable} Verifications: what they verify, the tests that check them",
        ":types: test",
        ":columns: id;verifies;method;links as \"checked by\";test_result as \"tests\"",
        ":colwidths: 22,22,14,22,20",
        ":style: table",
        ":sort: id",
        "```",
        "",
        "```{needtable} Tests: the result of the run that built this book",
        ":types: testcase",
        ":columns: id;title as \"pytest node ID\";result;links_back as \"checks\"",
        ":colwidths: 14,56,12,18",
        ":style: table",
        ":class: trace-tests",
        ":sort: id",
        "```",
        "",
        # sphinx-needs draws its Graphviz needflow for HTML only (5.1 warns and
        # drops it elsewhere): the PDF says so and keeps the tables
        "````{only} html",
        "```{needflow} The traceability chain: the unit requirement, the requirements that "
        "refine it, the verifications of each and the test cases of the run that built this "
        "book (the tables above hold the same links).",
        ":types: req;test;testcase",
        ":link_types: refines, verifies, links",
        ":show_link_names:",
        ":config: lefttoright",
        ":alt: The traceability chain as a diagram: the unit requirement, the requirements "
        "that refine it, the tests that verify each, and the test cases of the run that built "
        "this book; the tables above hold the same links.",
        "```",
        "````",
        "",
        "````{only} latex",
        "The HTML book draws this chain as a diagram (sphinx-needs' needflow, "
        "by Graphviz); the tables above hold the same links.",
        "````",
        "",
    ])


# --- the Sphinx extension -----------------------------------------------------

def _traced_test_case():
    from sphinxcontrib.test_reports.directives.test_case import TestCaseDirective

    class TracedTestCase(TestCaseDirective):
        """sphinx-test-reports' ``test-case``, with its JUnit file a dependency of the page."""

        def run(self, *args, **kwargs):
            env = self.state.document.settings.env
            if "file" in self.options:
                env.note_dependency(str((env.app.srcdir / self.options["file"]).resolve()))
            return super().run(*args, **kwargs)

    return TracedTestCase


def _config_inited(app, config):
    # relative :file: paths from the book's root (the repository), whatever
    # folder Jupyter Book generated its conf in
    config.tr_rootdir = app.srcdir
    app.add_directive(config.tr_case[0], _traced_test_case(), override=True)


def setup(app):
    # after sphinx-test-reports registered its directives (priority 500)
    app.connect("config-inited", _config_inited, priority=900)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv != ["--node-ids"]:
        print("usage: python -m derivations.book.trace --node-ids", file=sys.stderr)
        return 2
    print("\n".join(node_ids()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
