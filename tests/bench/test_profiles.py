# SPDX-License-Identifier: GPL-3.0-or-later
"""profiles: reading perf's and heaptrack's text."""
import pytest

from delfsbench.profiles import heap_frame_name, heap_shares, heap_size, perf_entries, strip_templates


def test_heaptrack_sizes_are_decimal():
    assert heap_size("86.05M") == pytest.approx(86.05e6)
    assert heap_size("711.81K") == pytest.approx(711810)
    assert heap_size("49B") == 49


def test_templates_and_arguments_are_stripped():
    assert strip_templates("std::vector<std::pair<int, double>>::push_back") == "std::vector::push_back"
    assert heap_frame_name("  delfs::(anonymous namespace)::load_<T>(int) const") == "delfs::anon::load_"


def test_perf_entries_keep_children_self_and_symbol():
    report = ("# comment\n"
              "    45.20%     1.10%  delfs-bench  delfs-bench  [.] delfs::refine3d::step2b<K>(Mesh&)\n"
              "     3.00%     3.00%  delfs-bench  libc.so      [.] memcpy\n")
    assert perf_entries(report) == [(45.2, 1.1, "delfs::refine3d::step2b(Mesh&)"), (3.0, 3.0, "memcpy")]


HEAP = """peak heap memory consumption: 100.00M
60.00M peak memory consumed over 10 calls from
CGAL::Triangulation_data_structure_3<X>::create_cell()
60.00M consumed over 10 calls from:
    delfs::Mesh3d::insert_on_segment()
      at mesh.cpp:1
    in /lib/x.so
30.00M peak memory consumed over 5 calls from
operator new(unsigned long)
25.00M consumed over 4 calls from:
    delfs::read_off()
and 5.00M from 1 other places
"""


def test_heap_shares_put_each_stack_in_its_first_group():
    groups = [("tetrahedra", r"Triangulation_data_structure_3"), ("input", r"read_off"), ("none", r"nothing")]
    total, shares, other = heap_shares(HEAP, groups)
    assert total == pytest.approx(100e6)
    assert shares["tetrahedra"] == pytest.approx(60e6)
    assert shares["input"] == pytest.approx(25e6)
    assert other == pytest.approx(5e6)  # the other places of operator new: no group
    assert shares["none"] == 0
    assert heap_shares("no peak here", groups) is None
