/*  elevator(F): the book's elevator with call buttons on at floors 1..F and the
    elevator at floor F // 2; the book's control
        while(some(n, on(n)), pi(n, ?(on(n)) : serve(n))) : park.
    Floors are numbers. The first execution serves floors 1..F in order, then parks:
    4F+2 actions when the start floor is not 1 (F = 1 or F >= 4). */

:- dynamic floors/1.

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

/* Successor state axioms, as the paper states currentFloor's. */
currentFloor(M, do(A, S)) :- A = up(M) ; A = down(M) ;
                             \+ A = up(_), \+ A = down(_), currentFloor(M, S).

currentFloor(M, s0) :- floors(F), M is F // 2.

on(M, do(A, S)) :- on(M, S), \+ A = turnoff(M).
on(N, s0) :- floors(F), between(1, F, N).

proc(goFloor(N), ?(currentFloor(N)) # up(N) # down(N)).
proc(serve(N), goFloor(N) : turnoff(N) : open : close).
proc(park, if(currentFloor(0), open, down(0) : open)).
proc(control, while(some(n, on(n)), pi(n, ?(on(n)) : serve(n))) : park).

/* The bench interface (run.pl). */
workload_setup(F) :- retractall(floors(_)), assertz(floors(F)).
workload_program(_, control).
workload_first(F, Trace) :-
    C0 is F // 2,
    numlist(1, F, Floors),
    serve_all(Floors, C0, C, Trace, Park),
    ( C =:= 0 -> Park = [open] ; Park = [down(0), open] ),
    length(Trace, L),    % 4F+2, one less when floor 1 is the start floor
    ( C0 =:= 1 -> L =:= 4 * F + 1 ; L =:= 4 * F + 2 ).
workload_count(_, none).   % (F!)^2 executions in Vanilla Golog; not benched

serve_all([], C, C, T, T).
serve_all([N|Ns], C0, C, T0, T) :-
    ( N =:= C0 -> T0 = T1 ; N > C0 -> T0 = [up(N)|T1] ; T0 = [down(N)|T1] ),
    T1 = [turnoff(N), open, close|T2],
    serve_all(Ns, N, C, T2, T).
