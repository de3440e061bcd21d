/*  maze(N): a corridor y = 0, x = 0..3N, from the start (0,0) to the goal (3N,0); below
    the corridor hang N dead-end rooms, room i (0 <= i < N) entered through a neck at
    (3i+1, 1) and filling x = 3i+1..3i+2, y = 2..N+1. The agent moves one cell per action
    and never revisits a cell. Directions are tried down, left, up, right, so the search
    walks every self-avoiding path in each room before it moves on: most of the time is
    backtracking. The first execution is 3N moves right.

    Fluents: path(P), the visited cells newest first (its head is the current cell), and
    at(X, Y), the current cell; both regress through the whole history, like the Lua
    domain's. */

:- dynamic rooms/1.

fluent(path/1).
fluent(at/2).

primitive_action(move(_)).

poss(move(D), S) :-
    path([X-Y|Rest], S), step(D, X, Y, X1, Y1), free(X1, Y1),
    \+ memberchk(X1-Y1, [X-Y|Rest]).

path(P, do(A, S)) :-
    path(P0, S),
    ( A = move(D) -> P0 = [X-Y|_], step(D, X, Y, X1, Y1), P = [X1-Y1|P0] ; P = P0 ).
path([0-0], s0).

at(X, Y, do(A, S)) :-
    at(X0, Y0, S),
    ( A = move(D) -> step(D, X0, Y0, X, Y) ; X = X0, Y = Y0 ).
at(0, 0, s0).

/* Rigid predicates. */
dir(down). dir(left). dir(up). dir(right).

step(down,  X, Y, X, Y1) :- Y1 is Y + 1.
step(left,  X, Y, X1, Y) :- X1 is X - 1.
step(up,    X, Y, X, Y1) :- Y1 is Y - 1.
step(right, X, Y, X1, Y) :- X1 is X + 1.

free(X, 0) :- rooms(N), X >= 0, X =< 3 * N.
free(X, 1) :- rooms(N), X >= 0, X < 3 * N, X mod 3 =:= 1.
free(X, Y) :- rooms(N), Y >= 2, Y =< N + 1, X >= 0, X < 3 * N, X mod 3 =\= 0.

/* The program: star(pi d. ?(dir(d)) : move(d)) : ?(at(3N, 0)). */

workload_setup(N) :- retractall(rooms(_)), assertz(rooms(N)).
workload_program(N, star(pi(d, ?(dir(d)) : move(d))) : ?(at(G, 0))) :- G is 3 * N.
workload_first(N, Trace) :- M is 3 * N, length(Trace, M), maplist(=(move(right)), Trace).
workload_count(_, none).
