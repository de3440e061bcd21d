/*  paper_elevator(K): the paper's elevator (SPEC section 14: on(3), on(5), floor 4),
    solved K times in a row; the many-small-calls latency workload. The control is the
    book's, as in elevator.pl, and the first execution is the paper's trace. */

fluent(on/1).
fluent(currentFloor/1).

primitive_action(up(_)).
primitive_action(down(_)).
primitive_action(turnoff(_)).
primitive_action(open).
primitive_action(close).

poss(up(N), S)      :- currentFloor(M, S), M < N.
poss(down(N), S)    :- currentFloor(M, S), M > N.
poss(turnoff(N), S) :- on(N, S).
poss(open, _).
poss(close, _).

currentFloor(M, do(A, S)) :- A = up(M) ; A = down(M) ;
                             \+ A = up(_), \+ A = down(_), currentFloor(M, S).

currentFloor(4, s0).

on(M, do(A, S)) :- on(M, S), \+ A = turnoff(M).
on(3, s0).
on(5, s0).

proc(goFloor(N), ?(currentFloor(N)) # up(N) # down(N)).
proc(serve(N), goFloor(N) : turnoff(N) : open : close).
proc(park, if(currentFloor(0), open, down(0) : open)).
proc(control, while(some(n, on(n)), pi(n, ?(on(n)) : serve(n))) : park).

workload_setup(_).
workload_program(_, control).
workload_repeat(K, K).     % run.pl solves the program K times
workload_first(_, [down(3), turnoff(3), open, close, up(5), turnoff(5), open, close,
                   down(0), open]).
workload_count(_, 4).      % each serving order twice (SPEC section 9)
