% plan.lp: a plan checked against rule files, step by step, with predicted states.
%
% The plan's own predicates carry time as their last argument; each step t is also a situation,
% so that rule files (which speak of situations T) apply to it unchanged: holds(t,F) is
% state(F,t), occurs(t,A) is plan(A,t).
%
% Reads:   init(F)        the state before the plan (facts, or externals set by assumptions)
%          plan(A,t)      the t-th action, t = 1..horizon (facts or externals)
%          item(I)        items whose absence counts as 0; kind(F,K) for fluents of which at most
%                         one holds at a time (facing, on): a new one of kind K replaces the old
%          fails/2, effect/3, may/3 from rule files; base.lp's helpers
%          #const horizon (steps grounded), #const max_count (inventory cap),
%          #const show_states (1: show the predicted states)
% Defines: state(F,t)     F holds before step t (t = 1 .. last executed step + 1)
%          executed(t)    steps 1..t all predicted to succeed
%          fail_at(R,t)   rule R predicts that step t fails (t the first failing step)
%          first_failure(t)
% Effects: gained/lost on the inventory from effect/3 (each distinct amount once; clamped to
%          0..max_count); becomes/stops of other fluents from effect/3 and from may/3 (a chance
%          fluent effect is what usually happens); chance inventory effects are not predicted.
% Shows:   fail_at/2, first_failure/1, state/2.
%
% Run: python -m clingo encodings/base.lp encodings/plan.lp RULES.lp PLAN.lp -c horizon=3

#const horizon = 1.
#const max_count = 9.
#const show_states = 1.
#defined init/1.
#defined plan/2.
#defined kind/2.
#defined effect/3.
#defined may/3.

time(1..horizon).
holds(T, F) :- state(F, T), time(T).
occurs(T, A) :- plan(A, T), reached(T).
state(F, 1) :- init(F).
reached(1).
reached(T + 1) :- executed(T), time(T + 1).

executed(T) :- occurs(T, _), not failed(T).
first_failure(T) :- occurs(T, _), failed(T).
fail_at(R, T) :- fails(R, T), first_failure(T).

% inventory after a successful step
gain(T, I, M) :- effect(_, T, gained(I, M)), executed(T).
loss(T, I, M) :- effect(_, T, lost(I, M)), executed(T).
moved(T, I) :- gain(T, I, _).
moved(T, I) :- loss(T, I, _).
new_count(T, I, N + G - L) :- executed(T), count(T, I, N), moved(T, I),
    G = #sum { M : gain(T, I, M) }, L = #sum { M : loss(T, I, M) }.
state(has(I, N), T + 1) :- executed(T), count(T, I, N), N > 0, not moved(T, I).
state(has(I, N), T + 1) :- new_count(T, I, N), N > 0, N <= max_count.
state(has(I, max_count), T + 1) :- new_count(T, I, N), N > max_count.

% other fluents: inertia, unless ended or replaced
starts(T, F) :- effect(_, T, becomes(F)), executed(T).
starts(T, F) :- may(_, T, becomes(F)), executed(T).
ends(T, F) :- effect(_, T, stops(F)), executed(T).
ends(T, F) :- may(_, T, stops(F)), executed(T).
replaced(T, F) :- state(F, T), kind(F, K), starts(T, G), kind(G, K), G != F.
inventory(has(I, N)) :- item(I), N = 1..max_count.
state(F, T + 1) :- state(F, T), executed(T), not inventory(F), not ends(T, F), not replaced(T, F).
state(F, T + 1) :- starts(T, F), not ends(T, F).

#show fail_at/2.
#show first_failure/1.
#show state(F, T) : state(F, T), show_states = 1.
