% consistency.lp: which rule fires on which transition, and what that says about the rule.
%
% Reads:   base.lp's helpers; outcome(T,ok|fail); rule(R) (every failure rule id, so that rules
%          that never fire are counted too); effect_rule(R), may_rule(R);
%          fails(R,T), effect(R,T,E), may(R,T,E) from rule files.
% Defines: predicted(T,P); support(R,T) (a failure rule fires on a failed transition);
%          contradicts(R,T) (it fires on a successful one); mispredicted(T);
%          for effect rules: effect_support(R,T,E) (the effect was observed),
%          effect_contradicts(R,T,E) (T succeeded and the effect was not observed).
% Shows:   per-rule counts stat(R, Fires, Support, Contradicts), mispredicted(T),
%          confusion(TP,FP,TN,FN), example(R,T) (the first contradicted transition of R).
%
% Run: python -m clingo encodings/base.lp encodings/consistency.lp RULES.lp FACTS.lp

#defined outcome/2.
#defined rule/1.
#defined effect_rule/1.
#defined may_rule/1.
#defined effect/3.
#defined may/3.

predicted(T, fail) :- failed(T).
predicted(T, ok) :- situation(T), not failed(T).
mispredicted(T) :- predicted(T, P), outcome(T, O), P != O.

support(R, T) :- fails(R, T), outcome(T, fail).
contradicts(R, T) :- fails(R, T), outcome(T, ok).

stat(R, F, S, C) :- rule(R),
    F = #count { T : fails(R, T) },
    S = #count { T : support(R, T) },
    C = #count { T : contradicts(R, T) }.

observed_effect(T, gained(I, N)) :- gained(T, I, N).
observed_effect(T, lost(I, N)) :- lost(T, I, N).
observed_effect(T, becomes(F)) :- becomes(T, F).
observed_effect(T, stops(F)) :- stops(T, F).

effect_support(R, T, E) :- effect(R, T, E), observed_effect(T, E).
effect_contradicts(R, T, E) :- effect(R, T, E), outcome(T, ok), not observed_effect(T, E).
stat(R, F, S, C) :- effect_rule(R),
    F = #count { T, E : effect(R, T, E) },
    S = #count { T, E : effect_support(R, T, E) },
    C = #count { T, E : effect_contradicts(R, T, E) }.
stat(R, F, S, 0) :- may_rule(R),
    F = #count { T, E : may(R, T, E) },
    S = #count { T, E : may(R, T, E), observed_effect(T, E) }.

confusion(TP, FP, TN, FN) :-
    TP = #count { T : predicted(T, fail), outcome(T, fail) },
    FP = #count { T : predicted(T, fail), outcome(T, ok) },
    TN = #count { T : predicted(T, ok), outcome(T, ok) },
    FN = #count { T : predicted(T, ok), outcome(T, fail) }.

example(R, T) :- rule(R), contradicts(R, _), T = #min { U : contradicts(R, U) }.
example(R, T) :- effect_rule(R), effect_contradicts(R, _, _), T = #min { U : effect_contradicts(R, U, _) }.

#show stat/4.
#show mispredicted/1.
#show confusion/4.
#show example/2.
