% base.lp: the vocabulary's helpers, shared by every encoding and every rule file.
%
% Reads:   holds(T,F)   fluent F true before the action of situation T
%          occurs(T,A)  the action of T
%          after(T,F)   fluent F true after the action (only for effect checking)
%          item(I)      the items whose absence counts as 0 (the facts generator lists them)
%          fails(R,T)   failure rules (from rule files)
% Defines: situation(T), count(T,I,N) (absent items at 0), failed(T),
%          count_after(T,I,N), gained(T,I,N), lost(T,I,N), becomes(T,F), stops(T,F).
% Shows:   nothing (include it from an encoding that does).
%
% Run alone: clingo encodings/base.lp facts.lp

#defined holds/2.
#defined occurs/2.
#defined after/2.
#defined item/1.
#defined fails/2.

situation(T) :- occurs(T, _).

has_some(T, I) :- holds(T, has(I, _)).
count(T, I, N) :- holds(T, has(I, N)).
count(T, I, 0) :- situation(T), item(I), not has_some(T, I).

failed(T) :- fails(_, T).

has_some_after(T, I) :- after(T, has(I, _)).
count_after(T, I, N) :- after(T, has(I, N)).
count_after(T, I, 0) :- observed(T), has_some(T, I), not has_some_after(T, I).
observed(T) :- after(T, _).

gained(T, I, M - N) :- count_after(T, I, M), count(T, I, N), M > N.
gained(T, I, M) :- count_after(T, I, M), observed(T), not has_some(T, I), M > 0.
lost(T, I, N - M) :- count_after(T, I, M), count(T, I, N), M < N.

inventory_fluent(has(I, N)) :- holds(_, has(I, N)).
inventory_fluent(has(I, N)) :- after(_, has(I, N)).
becomes(T, F) :- after(T, F), not holds(T, F), not inventory_fluent(F).
stops(T, F) :- holds(T, F), observed(T), not after(T, F), not inventory_fluent(F).
