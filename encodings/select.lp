% select.lp: budgeted rule selection. Choose the candidate failure rules that explain the most
% mispredicted transitions, with at most `budget` rules, each precise enough, then as few and as
% small rules as possible.
%
% Reads (facts as walle_asp.selection writes them, transitions already grouped):
%   candidate(R, S)    R is a candidate failure rule with S body literals
%   fires_on(R, F, N)  R fires on F failed and N successful transitions
%   group(G, W)        G stands for W mispredicted failed transitions on which the same
%                      candidates fire
%   covers(R, G)       R fires on the transitions of group G
%   seed(R)            R is in the greedy answer (read only with --heuristic=Domain)
%   limit(K)           at most K rules (Python declares it #external and switches one K on
%                      per solve, so that one grounding answers several budgets)
% Parameters (-c name=value):
%   budget             at most this many rules; -1 (the default): no limit
%   tau, tau_scale     a chosen rule's precision F/(F+N) is at least tau/tau_scale; the default
%                      100/100 forbids a chosen rule to fire on any successful transition;
%                      -c tau=95 asks for 95 %
%   at_least           the chosen rules cover at least this weight (the greedy answer's coverage:
%                      it prunes the search and never cuts off an optimum); default 0
%   rule_cost, cost_scale  each chosen rule costs rule_cost/cost_scale uncovered transitions at
%                      the top priority (a Lagrangian price for the budget); default 0: none
% Defines: selected(R); covered(G).
% Shows:   selected/1.
% Optimises, by priority: least uncovered weight, plus any rule prices (@3); fewest rules (@2);
%                         fewest body literals (@1).
%
% Run: python -m clingo encodings/select.lp FACTS.lp --opt-strategy=usc -c budget=30

#defined candidate/2.
#defined fires_on/3.
#defined group/2.
#defined covers/2.
#defined seed/1.
#defined limit/1.

#const budget = -1.
#const tau = 100.
#const tau_scale = 100.
#const at_least = 0.
#const rule_cost = 0.
#const cost_scale = 1.

{ selected(R) } :- candidate(R, _).

:- selected(R), fires_on(R, F, N), tau_scale * F < tau * (F + N).
:- budget >= 0, #count { R : selected(R) } > budget.
:- limit(K), #count { R : selected(R) } > K.

covered(G) :- covers(R, G), selected(R).
:- #sum { W, G : covered(G), group(G, W) } < at_least.

#minimize { W * cost_scale@3, group, G : group(G, W), not covered(G) }.
#minimize { rule_cost@3, rule, R : selected(R) }.
#minimize { 1@2, R : selected(R) }.
#minimize { S@1, R : selected(R), candidate(R, S) }.

#heuristic selected(R) : seed(R). [1, true]

#show selected/1.
