/*  queens_scan(N): the same Prolog domain as queens(N) (queens.pl). Its poss/2 already
    finds the placed queens by walking the situation term (queen/3 regresses through S),
    which is what the Lua domain queens_scan.lua does with the situation table s. */

:- include(queens).
