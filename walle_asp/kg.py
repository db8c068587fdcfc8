"""The knowledge graph: what each action requires, consumes and produces, and where things come from.

Built with networkx from what a rule set's world model predicts (learned, hand-written or a
world's true rules) and, for provenance, the transitions it was learnt from. Edges, each with the
rule ids behind it, how many transitions of the action there are and a few of their ids:

* ``requires``      action -> item (``amount``): a failure rule ``count(T,I,N), N < k``
* ``needs_nearby``  action -> material: a failure rule ``not holds(T,near(M))``
* ``consumes``      action -> item (``amount``): an effect ``lost(I,N)``
* ``produces``      action -> item (``amount``, ``probability`` for chance rules): ``gained(I,N)``
* ``collected_from`` item -> material: ``collect(M)`` or ``drink(M)`` produces the item
* ``leaves``        action -> material (``probability`` for chance rules): a collect or drink
  leaves the material in the cell it worked on, an effect ``becomes(facing(M))`` (water collected
  where it leaves lava: the way to lava that is not in reach)

Exported as ASP facts (a rule file of auxiliary facts that rules may read: ``kg_requires/3``,
``kg_needs_nearby/2``, ``kg_consumes/3``, ``kg_produces/3``, ``kg_collected_from/2``, ``kg_leaves/2``), as GraphML and
as a picture.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from pathlib import Path

import clingo.ast as A
import networkx as nx

from .astwalk import ground_text, walk
from .glosses import edge_chance
from .records import RuleFileHeader, RuleSet, Transition, atomic_write_text
from .solver import Source, parse_ast

EDGE_KINDS = ("requires", "needs_nearby", "consumes", "produces", "collected_from", "leaves")


class KnowledgeGraph:
    def __init__(self) -> None:
        self.graph = nx.MultiDiGraph()

    def add(self, kind: str, source: str, target: str, *, rule: str, support: int = 0, transitions: Iterable[str] = (), amount: int | None = None, probability: float | None = None) -> None:
        for node, role in ((source, "action" if "(" in source else "thing"), (target, "thing")):
            if node not in self.graph:
                self.graph.add_node(node, role=role)
        key = (kind, amount)
        data = self.graph.get_edge_data(source, target, key)
        if data is None:
            self.graph.add_edge(source, target, key=key, kind=kind, amount=amount, probability=probability, rules=[rule], support=support, transitions=sorted(transitions)[:10])
        else:
            if rule not in data["rules"]:
                data["rules"].append(rule)
            data["support"] += support
            data["transitions"] = sorted(set(data["transitions"]) | set(transitions))[:10]

    def edges(self, kind: str | None = None) -> list[tuple[str, str, dict]]:
        return sorted(((u, v, d) for u, v, d in self.graph.edges(data=True) if kind is None or d["kind"] == kind), key=lambda e: (e[2]["kind"], e[0], e[1], e[2]["amount"] or 0))

    def producers(self, item: str) -> list[tuple[str, int | None, float | None]]:
        """Actions that produce ``item``: (action, amount, probability or None when certain)."""
        return [(u, d["amount"], d["probability"]) for u, v, d in self.edges("produces") if v == item]

    def requirements(self, action: str) -> list[tuple[str, str, int | None]]:
        """What ``action`` needs: (kind, thing, amount) for requires and needs_nearby edges."""
        return [(d["kind"], v, d["amount"]) for u, v, d in self.edges() if u == action and d["kind"] in ("requires", "needs_nearby")]

    def to_facts(self, header: RuleFileHeader | None = None) -> str:
        lines = []
        if header is not None:
            lines += [f"% {k}: {v}" for k, v in (("title", header.title), ("env", header.env), ("world", header.world), ("learner", header.learner), ("date", header.date)) if v]
            lines.append("")
        by_kind: dict[str, list[str]] = {}
        for u, v, d in self.edges():
            args = [u, v] if d["amount"] is None else [u, v, str(d["amount"])]
            if d["kind"] == "collected_from":
                args = [u, v]
            by_kind.setdefault(d["kind"], []).append(f"kg_{d['kind']}({','.join(args)}).")
        glosses = {
            "requires": "kg_requires/3: the action fails without this many of the item",
            "needs_nearby": "kg_needs_nearby/2: the action fails without the material nearby",
            "consumes": "kg_consumes/3: the action uses this many of the item",
            "produces": "kg_produces/3: the action gives this many of the item (perhaps only sometimes)",
            "collected_from": "kg_collected_from/2: collecting or drinking the material gives the item",
            "leaves": "kg_leaves/2: the collect or drink leaves this material where it worked (perhaps only sometimes)",
        }
        for kind in EDGE_KINDS:
            if kind in by_kind:
                lines.append(f"% {glosses[kind]}")
                lines.extend(sorted(set(by_kind[kind])))
                lines.append("")
        return "\n".join(lines).rstrip("\n") + "\n"

    def write_graphml(self, path: str | Path) -> None:
        g = nx.MultiDiGraph()
        for n, d in self.graph.nodes(data=True):
            g.add_node(n, **d)
        for u, v, d in self.graph.edges(data=True):
            g.add_edge(u, v, kind=d["kind"], amount=-1 if d["amount"] is None else d["amount"], probability=-1.0 if d["probability"] is None else d["probability"], rules=" ".join(d["rules"]), support=d["support"], transitions=" ".join(d["transitions"]))
        atomic_write_text(path, "\n".join(nx.generate_graphml(g)) + "\n")

    def draw(self, path: str | Path, title: str = "") -> None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        colours = {"requires": "tab:red", "needs_nearby": "tab:orange", "consumes": "tab:purple", "produces": "tab:green", "collected_from": "tab:blue", "leaves": "tab:brown"}
        g = self.graph
        fig, ax = plt.subplots(figsize=(14, 10))
        pos = nx.spring_layout(nx.Graph(g), seed=0, k=1.5 / max(1, len(g)) ** 0.5) if len(g) > 1 else {n: (0, 0) for n in g}
        actions = [n for n, d in g.nodes(data=True) if d.get("role") == "action"]
        things = [n for n in g if n not in set(actions)]
        nx.draw_networkx_nodes(g, pos, nodelist=actions, node_color="#dde7f5", node_shape="s", node_size=900, ax=ax)
        nx.draw_networkx_nodes(g, pos, nodelist=things, node_color="#f5ecd8", node_size=700, ax=ax)
        nx.draw_networkx_labels(g, pos, font_size=7, ax=ax)
        for kind, colour in colours.items():
            edges = [(u, v) for u, v, d in g.edges(data=True) if d["kind"] == kind]
            nx.draw_networkx_edges(g, pos, edgelist=edges, edge_color=colour, arrows=True, arrowsize=12, ax=ax, connectionstyle="arc3,rad=0.08", node_size=800)
        ax.legend(handles=[plt.Line2D([0], [0], color=c, label=k) for k, c in colours.items()], loc="lower left", fontsize=8)
        ax.set_title(title or "knowledge graph")
        ax.axis("off")
        fig.tight_layout()
        path = Path(path)
        tmp = path.with_name(f".{path.name}.tmp.png")
        fig.savefig(tmp, dpi=110)
        plt.close(fig)
        tmp.replace(path)


PROBE_COUNT = 5
def _ground_actions(rulesets: Sequence[RuleSet]) -> set[str]:
    """Ground action terms that rules name in ``occurs(T, A)``."""
    found: set[str] = set()
    for rs in rulesets:
        for rule in rs.rules:
            def visit(stm: A.AST) -> None:
                for n in walk(stm):
                    if n.ast_type == A.ASTType.SymbolicAtom and n.symbol.ast_type == A.ASTType.Function and n.symbol.name == "occurs" and len(n.symbol.arguments) == 2:
                        text = ground_text(n.symbol.arguments[1])
                        if text:
                            found.add(text)
            parse_ast(Source(rule.id, rule.clause), visit)
    return found


def _fluent_constants(rulesets: Sequence[RuleSet], transitions: Sequence[Transition]) -> tuple[set[str], set[str]]:
    """Items and materials the rules and transitions speak of."""
    items, materials = set(), set()
    texts = [r.clause for rs in rulesets for r in rs.rules] + [f for t in transitions for f in t.before]
    for text in texts:
        items.update(re.findall(r"has\(([a-z_][a-z0-9_]*),", text))
        items.update(re.findall(r"count\(T,([a-z_][a-z0-9_]*),", text))
        items.update(re.findall(r"(?:gained|lost)\(([a-z_][a-z0-9_]*),", text))
        materials.update(re.findall(r"near\(([a-z_][a-z0-9_]*)\)", text))
    return items, materials


def _probe_state(model, rich: list[str], action: str) -> list[str] | None:
    """``rich``, or for an action that fails there only for what it must face (a ripe plant to
    eat), ``rich`` facing that; None when it fails either way."""
    judgement = model.check(rich, action)
    if judgement.ok:
        return rich
    faced = [r.subject for r in judgement.missing if r.kind == "need" and r.subject.startswith("facing(")]
    if len(faced) != 1:
        return None
    probe = [f for f in rich if not f.startswith("facing(")] + faced
    return probe if model.check(probe, action).ok else None


def build(rulesets: RuleSet | Sequence[RuleSet], transitions: Sequence[Transition] = (), *, actions: Iterable[str] = ()) -> KnowledgeGraph:
    """The knowledge graph of ``rulesets``, read off what their world model predicts.

    Every action (those the rules name, those in ``transitions``, and ``actions``) is probed in a
    rich state (``PROBE_COUNT`` of every item, every material near, facing grass): the effects it is
    predicted to have give ``produces`` and ``consumes``; taking one item away (then finding the least
    amount that works) gives ``requires``; taking one material away from near gives ``needs_nearby``.
    Reading the rules' meaning rather than their syntax, this works for any rule file: learnt rules,
    the common-sense prior, a world's true rules with their auxiliary predicates. With ``transitions``,
    edges name the transitions of that action.
    """
    from .worldmodel import WorldModel

    rulesets = [rulesets] if isinstance(rulesets, RuleSet) else list(rulesets)
    universe = sorted(_ground_actions(rulesets) | {t.action for t in transitions} | set(actions))
    items, materials = _fluent_constants(rulesets, transitions)
    items -= {"health", "food", "drink", "energy"} - items
    model = WorldModel(rulesets)
    rich = [f"has({i},{PROBE_COUNT})" for i in sorted(items)] + [f"near({m})" for m in sorted(materials)] + ["facing(grass)", "on(grass)"]
    glosses = {r.id: r.gloss for rs in rulesets for r in rs.rules}
    by_action: dict[str, list[str]] = {}
    for t in transitions:
        by_action.setdefault(t.action, []).append(t.id)
    kg = KnowledgeGraph()
    for action in universe:
        seen = by_action.get(action, ())
        probe = _probe_state(model, rich, action)
        if probe is None:
            continue
        for rule_id, kind, effect in model.effects(probe, action):
            probability = None
            if kind == "may":
                probability = edge_chance(glosses.get(rule_id, ""))
                probability = 0.5 if probability is None else probability
            left = re.fullmatch(r"becomes\(facing\(([a-z_][a-z0-9_]*)\)\)", effect)
            if left and action.startswith(("collect(", "drink(")) and left.group(1) != action.split("(", 1)[1][:-1]:
                kg.add("leaves", action, left.group(1), rule=rule_id, support=len(seen), transitions=seen, probability=probability)
                continue
            match = re.fullmatch(r"(gained|lost)\(([a-z_][a-z0-9_]*),(-?\d+)\)", effect)
            if not match or int(match.group(3)) <= 0:
                continue
            verb, item, amount = match.group(1), match.group(2), int(match.group(3))
            edge = "produces" if verb == "gained" else "consumes"
            kg.add(edge, action, item, rule=rule_id, support=len(seen), transitions=seen, amount=amount, probability=probability)
            if edge == "produces" and action.startswith(("collect(", "drink(")):
                kg.add("collected_from", item, action.split("(", 1)[1][:-1], rule=rule_id, support=len(seen), transitions=seen)
        for item in sorted(items):
            without = [f for f in probe if f != f"has({item},{PROBE_COUNT})"]
            lacking = model.check(without, action)
            if lacking.ok:
                continue
            need = next((k for k in range(1, PROBE_COUNT + 1) if model.check(without + [f"has({item},{k})"], action).ok), PROBE_COUNT)
            kg.add("requires", action, item, rule=",".join(lacking.rules), support=len(seen), transitions=seen, amount=need)
        for material in sorted(materials):
            without = [f for f in probe if f != f"near({material})"]
            lacking = model.check(without, action)
            if not lacking.ok:
                kg.add("needs_nearby", action, material, rule=",".join(lacking.rules), support=len(seen), transitions=seen)
    return kg
