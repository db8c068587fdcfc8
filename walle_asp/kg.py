"""The knowledge graph: what each action requires, consumes and produces, and where things come from.

Built with networkx from a rule set (learned or hand-written) and, for provenance, the transitions
it was learnt from. Edges, each with the rule ids behind it, how many transitions support it and a
few of their ids:

* ``requires``      action -> item (``amount``): a failure rule ``count(T,I,N), N < k``
* ``needs_nearby``  action -> material: a failure rule ``not holds(T,near(M))``
* ``consumes``      action -> item (``amount``): an effect ``lost(I,N)``
* ``produces``      action -> item (``amount``, ``probability`` for chance rules): ``gained(I,N)``
* ``collected_from`` item -> material: ``collect(M)`` or ``drink(M)`` produces the item

Exported as ASP facts (a rule file of auxiliary facts that rules may read: ``kg_requires/3``,
``kg_needs_nearby/2``, ``kg_consumes/3``, ``kg_produces/3``, ``kg_collected_from/2``), as GraphML and
as a picture.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from pathlib import Path

import clingo
import clingo.ast as A
import networkx as nx

from .records import RuleFileHeader, RuleSet, Transition, atomic_write_text
from .solver import Source, parse_ast

EDGE_KINDS = ("requires", "needs_nearby", "consumes", "produces", "collected_from")
_FREQ = re.compile(r"observed after (\d+)% of successes")


def _walk(node):
    yield node
    for key in node.child_keys:
        child = getattr(node, key)
        if isinstance(child, A.AST):
            yield from _walk(child)
        elif child is not None:
            for item in child:
                if isinstance(item, A.AST):
                    yield from _walk(item)


def _ground(term: A.AST) -> str | None:
    """The term's text when it has no variable."""
    if any(n.ast_type == A.ASTType.Variable for n in _walk(term)):
        return None
    return str(term)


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

        colours = {"requires": "tab:red", "needs_nearby": "tab:orange", "consumes": "tab:purple", "produces": "tab:green", "collected_from": "tab:blue"}
        g = self.graph
        fig, ax = plt.subplots(figsize=(14, 10))
        pos = nx.kamada_kawai_layout(nx.Graph(g)) if len(g) > 1 else {n: (0, 0) for n in g}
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


def build(rulesets: RuleSet | Sequence[RuleSet], transitions: Sequence[Transition] = ()) -> KnowledgeGraph:
    """The knowledge graph of ``rulesets``; with ``transitions``, edges name the ones behind them."""
    from .consistency import fire_table

    rulesets = [rulesets] if isinstance(rulesets, RuleSet) else list(rulesets)
    fires = fire_table(rulesets, transitions).fires if transitions else {}
    by_action: dict[str, list[str]] = {}
    for t in transitions:
        if t.success:
            by_action.setdefault(t.action, []).append(t.id)
    kg = KnowledgeGraph()
    for rs in rulesets:
        for rule in rs.rules:
            if rule.kind == "aux":
                continue

            def visit(stm: A.AST, rule=rule) -> None:
                if stm.ast_type != A.ASTType.Rule:
                    return
                _edges_of(kg, rule, stm, fires.get(rule.id, ()), by_action)

            parse_ast(Source(rule.id, rule.clause), visit)
    return kg


def _edges_of(kg: KnowledgeGraph, rule, stm: A.AST, fired: Iterable[str], successes: dict[str, list[str]]) -> None:
    action = None
    for lit in stm.body:
        if lit.ast_type == A.ASTType.Literal and lit.sign == A.Sign.NoSign and lit.atom.ast_type == A.ASTType.SymbolicAtom:
            sym = lit.atom.symbol
            if sym.ast_type == A.ASTType.Function and sym.name == "occurs" and len(sym.arguments) == 2:
                action = _ground(sym.arguments[1])
    if action is None:
        return
    support = rule.provenance.support or 0
    if rule.kind == "fail":
        comparisons = {}
        for n in _walk(stm):
            if n.ast_type == A.ASTType.Comparison and len(n.guards) == 1 and n.term.ast_type == A.ASTType.Variable:
                g = n.guards[0]
                if g.comparison == A.ComparisonOperator.LessThan and g.term.ast_type == A.ASTType.SymbolicTerm and g.term.symbol.type == clingo.SymbolType.Number:
                    comparisons[n.term.name] = g.term.symbol.number
        for lit in stm.body:
            if lit.ast_type != A.ASTType.Literal or lit.atom.ast_type != A.ASTType.SymbolicAtom:
                continue
            sym = lit.atom.symbol
            if sym.ast_type != A.ASTType.Function:
                continue
            if sym.name == "count" and lit.sign == A.Sign.NoSign and sym.arguments[2].ast_type == A.ASTType.Variable:
                item, var = _ground(sym.arguments[1]), sym.arguments[2].name
                if item and var in comparisons:
                    kg.add("requires", action, item, rule=rule.id, support=support, transitions=fired, amount=comparisons[var])
            elif sym.name == "holds" and lit.sign == A.Sign.Negation:
                fluent = sym.arguments[1]
                if fluent.ast_type == A.ASTType.Function and fluent.name == "near" and len(fluent.arguments) == 1:
                    material = _ground(fluent.arguments[0])
                    if material:
                        kg.add("needs_nearby", action, material, rule=rule.id, support=support, transitions=fired)
        return
    head = stm.head.atom.symbol
    effect = head.arguments[2]
    if effect.ast_type != A.ASTType.Function or effect.name not in ("gained", "lost") or len(effect.arguments) != 2:
        return
    item, amount = _ground(effect.arguments[0]), _ground(effect.arguments[1])
    if item is None or amount is None or not amount.lstrip("-").isdigit():
        return
    probability = None
    if rule.kind == "may":
        match = _FREQ.search(rule.gloss)
        probability = int(match.group(1)) / 100 if match else 0.5
    kind = "produces" if effect.name == "gained" else "consumes"
    kg.add(kind, action, item, rule=rule.id, support=support, transitions=successes.get(action, ()), amount=int(amount), probability=probability)
    if kind == "produces" and action.startswith(("collect(", "drink(")):
        material = action.split("(", 1)[1][:-1]
        kg.add("collected_from", item, material, rule=rule.id, support=support, transitions=successes.get(action, ()))
