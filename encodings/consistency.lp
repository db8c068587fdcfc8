% consistency.lp: which rule fires on which situation, and what that says about each rule.
%
% Reads:   base.lp's helpers; per situation either outcome(T,ok|fail) (one transition) or
%          n(C,ok|fail,W) with own(R,C) (a class of W transitions rule R cannot tell apart, see
%          walle_asp/situations.py); rule(R), effect_rule(R), may_rule(R): the rule ids, so that
%          rules that never fire are counted too; fails(R,T), effect(R,T,E), may(R,T,E) from rule files.
% Defines: weight(T,O,W); predicted(T,ok|fail); support(R,T) (a failure rule fires on a failed
%          transition); contradicts(R,T) (it fires on a successful one); for effect rules
%          effect_support(R,T,E) (the effect was observed: gained/lost as counted, becomes(F)
%          when F holds after the action, stops(F) when it does not) and effect_contradicts(R,T,E)
%          (T succeeded without it); a chance rule (may/3) contradicts no single transition, but is
%          refuted(R) when its effect shows in none of at least N successes it fires on
%          (evidence(R,N), default may_evidence = 5).
% Shows:   stat(R,Fires,Support,Contradicts) per rule, fires(R,T), example(R,T) (a situation R
%          contradicts); on plain transitions also confusion(TP,FP,TN,FN) (failure is the positive
%          class) and mispredicted(T). With classes, the caller unions the members of the classes
%          each rule fires on to get the transitions predicted to fail.
%
% Run: python -m clingo encodings/base.lp encodings/consistency.lp RULES.lp FACTS.lp

#const may_evidence = 5.
#defined outcome/2.
#defined n/3.
#defined own/2.
#defined evidence/2.
#defined rule/1.
#defined effect_rule/1.
#defined may_rule/1.
#defined effect/3.
#defined may/3.

weight(T, O, W) :- n(T, O, W).
weight(T, O, 1) :- outcome(T, O).

% With classes, a rule is judged on the classes it owns; on plain transitions, on all of them.
classes :- own(_, _).
judged(R, T) :- own(R, T).
judged(R, T) :- rule(R), situation(T), not classes.
judged(R, T) :- effect_rule(R), situation(T), not classes.
judged(R, T) :- may_rule(R), situation(T), not classes.
fires(R, T) :- fails(R, T), judged(R, T).

predicted(T, fail) :- failed(T), not classes.
predicted(T, ok) :- situation(T), not failed(T), not classes.

support(R, T) :- fires(R, T), weight(T, fail, _).
contradicts(R, T) :- fires(R, T), weight(T, ok, _).

stat(R, F, S, C) :- rule(R),
    F = #sum { W, T, O : fires(R, T), weight(T, O, W) },
    S = #sum { W, T : fires(R, T), weight(T, fail, W) },
    C = #sum { W, T : fires(R, T), weight(T, ok, W) }.

observed_effect(T, gained(I, N)) :- gained(T, I, N).
observed_effect(T, lost(I, N)) :- lost(T, I, N).
observed_effect(T, becomes(F)) :- effect(_, T, becomes(F)), after(T, F).
observed_effect(T, stops(F)) :- effect(_, T, stops(F)), observed(T), not after(T, F).

effect_support(R, T, E) :- effect(R, T, E), judged(R, T), observed_effect(T, E).
effect_contradicts(R, T, E) :- effect(R, T, E), judged(R, T), weight(T, ok, _), not observed_effect(T, E).
stat(R, F, S, C) :- effect_rule(R),
    F = #sum { W, T, E : effect(R, T, E), judged(R, T), weight(T, ok, W) },
    S = #sum { W, T, E : effect_support(R, T, E), weight(T, ok, W) },
    C = #sum { W, T, E : effect_contradicts(R, T, E), weight(T, ok, W) }.
% A chance rule is refuted when its effect never shows in at least N successes it fires on:
% evidence(R,N) when the caller states N (from the rule's probability: (1-p)^N < 1%), else
% may_evidence.
may_stat(R, F, S) :- may_rule(R),
    F = #sum { W, T, E : may(R, T, E), judged(R, T), weight(T, ok, W) },
    S = #sum { W, T, E : may(R, T, E), judged(R, T), observed_effect(T, E), weight(T, ok, W) }.
stat(R, F, S, 0) :- may_stat(R, F, S), S > 0.
needed(R, N) :- evidence(R, N).
needed(R, may_evidence) :- may_rule(R), not stated(R).
stated(R) :- evidence(R, _).
stat(R, F, 0, 0) :- may_stat(R, F, 0).
refuted(R) :- may_stat(R, F, 0), needed(R, N), F >= N.
observed_effect(T, becomes(F)) :- may(_, T, becomes(F)), after(T, F).
observed_effect(T, stops(F)) :- may(_, T, stops(F)), observed(T), not after(T, F).

confusion(TP, FP, TN, FN) :- not classes,
    TP = #sum { W, T : predicted(T, fail), weight(T, fail, W) },
    FP = #sum { W, T : predicted(T, fail), weight(T, ok, W) },
    TN = #sum { W, T : predicted(T, ok), weight(T, ok, W) },
    FN = #sum { W, T : predicted(T, ok), weight(T, fail, W) }.
mispredicted(T) :- predicted(T, P), outcome(T, O), P != O.

example(R, T) :- rule(R), contradicts(R, _), T = #min { U : contradicts(R, U) }.
example(R, T) :- effect_rule(R), effect_contradicts(R, _, _), T = #min { U : effect_contradicts(R, U, _) }.

#show stat/4.
#show fires/2.
#show confusion/4.
#show mispredicted/1.
#show example/2.
#show refuted/1.
