#pragma once
// The small STRIPS task the heuristics tests share (relaxed_costs_test.cc,
// relaxed_plan_test.cc, heuristics_test.cc): a chain start -> p1 -> p2 ->
// p3, a side branch q1, conjunctions over them, an action that needs what
// nothing makes, and nodes to link. Expected values are worked out by hand
// in the tests' comments.

#include <string_view>

namespace ipem::plugins::testing {

inline constexpr std::string_view kChainDomain = R"(
(define (domain chain)
  (:requirements :strips :typing :negative-preconditions :equality)
  (:types node)
  (:predicates (start) (p1) (p2) (p3) (q1) (both) (joined) (never) (after-never)
               (ready ?n - node) (link ?a ?b - node) (twin ?a ?b - node) (used))
  (:action one :parameters ()
    :precondition (start) :effect (p1))
  (:action two :parameters ()
    :precondition (p1) :effect (p2))
  (:action three :parameters ()
    :precondition (and (p2) (not (p3))) :effect (and (p3) (not (start))))
  (:action side :parameters ()
    :precondition (start) :effect (q1))
  (:action pair-up :parameters ()
    :precondition (and (p1) (q1)) :effect (both))
  (:action join :parameters ()
    :precondition (and (p2) (q1)) :effect (joined))
  (:action dead :parameters ()
    :precondition (never) :effect (after-never))
  (:action connect :parameters (?a ?b - node)
    :precondition (and (ready ?a) (ready ?b)) :effect (and (link ?a ?b) (twin ?a ?b)))
  (:action use :parameters (?a ?b - node)
    :precondition (and (link ?a ?b) (twin ?a ?b)) :effect (used)))
)";

inline constexpr std::string_view kChainProblem = R"(
(define (problem chain-1) (:domain chain)
  (:objects n1 n2 n3 - node)
  (:init (start) (ready n1) (ready n2) (link n1 n2) (twin n3 n3))
  (:goal (and (p3) (joined))))
)";

}  // namespace ipem::plugins::testing
