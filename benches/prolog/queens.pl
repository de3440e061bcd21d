/*  queens(N): place(R, C) puts a queen on row R, column C; Poss rejects a square that
    a placed queen attacks (same column or diagonal; rows are distinct by construction).
    The fluent queen(R, C) holds the placed queens. The program places rows 1..N in
    order, each by pi over the columns, so each solution is reached exactly once. */

:- dynamic size/1.

fluent(queen/2).

primitive_action(place(_, _)).

poss(place(R, C), S) :-
    \+ ( queen(R1, C1, S), ( C1 =:= C ; abs(R - R1) =:= abs(C - C1) ) ).

queen(R, C, do(A, S)) :- A = place(R, C) ; queen(R, C, S).
queen(_, _, s0) :- fail.

/* Rigid predicates (not fluents): holds/2 calls them as they are. */
col(C) :- size(N), between(1, N, C).
last_row(R) :- size(R).
next_row(R, R1) :- size(N), R < N, R1 is R + 1.

proc(rows(R), pi(c, ?(col(c)) : place(R, c) :
                    if(last_row(R), ?(true), pi(r, ?(next_row(R, r)) : rows(r))))).

workload_setup(N) :- retractall(size(_)), assertz(size(N)).
workload_program(_, rows(1)).
/* Lexicographically first solutions, from an independent plain backtracking solver
   (benches/lua/queens_oracle.lua, plain backtracking without Golog). */
workload_first(N, Trace) :- first_columns(N, Cs), placements(Cs, 1, Trace).
workload_count(8, 92).
workload_count(10, 724).
workload_count(N, none) :- N \== 8, N \== 10.

first_columns(8, [1,5,8,6,3,7,2,4]).
first_columns(20, [1,3,5,2,4,13,15,12,18,20,17,9,16,19,8,10,7,14,6,11]).

placements([], _, []).
placements([C|Cs], R, [place(R, C)|T]) :- R1 is R + 1, placements(Cs, R1, T).
