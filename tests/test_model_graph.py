"""The one component walk: order, isolated nodes, and a path too long for recursion."""

from conro.model.graph import component, components, loops, spanning_tree


def test_components_come_in_the_order_of_their_first_node():
    edges = {1: [2], 2: [1, 3], 3: [2], 4: [], 5: [6], 6: [5]}
    got = list(components([4, 6, 1, 2, 3, 5], edges.__getitem__))
    assert [sorted(c) for c in got] == [[4], [5, 6], [1, 2, 3]]
    assert got[1][0] == 6 and got[2][0] == 1  # each starts where the walk did


def test_a_long_path_is_one_component_and_a_node_its_neighbours_skip_is_left_out():
    n = 200_000
    path = lambda k: [j for j in (k - 1, k + 1) if 0 <= j < n]  # noqa: E731
    (only,) = components(range(n), path)
    assert len(only) == n and len(set(only)) == n
    assert component(0, lambda k: [j for j in path(k) if j != 3]) == {0, 1, 2}


def test_the_spanning_tree_is_breadth_first_and_the_other_edges_close_loops():
    # a square 1-2-3-4-1 with a tail 3-5; edges named by their ends, the same from both
    ends = ["12", "23", "34", "41", "35"]
    edges = lambda n: [(e, int(e.replace(str(n), "", 1))) for e in ends if str(n) in e]  # noqa: E731
    order, via = spanning_tree(1, edges)
    assert order == [1, 2, 4, 3, 5] and via[1] is None
    assert via[3] == (2, "23") and via[5] == (3, "35")
    assert loops(order, edges, via) == ["34"]
    order, via = spanning_tree(1, edges, known={4})  # 4 is placed already: 41 closes a loop
    assert order == [1, 2, 3, 5] and loops(order, edges, via) == ["41", "34"]
