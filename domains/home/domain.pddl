; The home of "Courteous Anticipation" (Talukder et al.), as Courtesy builds it.
;
; Two organisers with the same capabilities - a kitchen organiser and a living-room organiser -
; share a multi-room home. They differ only in their responsibilities, so any gain from
; courtesy here comes from reasoning about what the other robot will be asked to do.
;
; One robot acts at a time, (acting ?r). Costs are tenths of a second: move = travel time
; between the two fixtures, every other action 1 s.
(define (domain home)
  (:requirements :strips :typing :negative-preconditions :equality :disjunctive-preconditions
                 :existential-preconditions :universal-preconditions :action-costs)
  (:types robot location item - object
          food dishware trash pillow stationery gadget - item)
  (:predicates
    (robot-at ?r - robot ?l - location)
    (at ?i - item ?l - location)
    (holding ?r - robot ?i - item)
    (hand-free ?r - robot)
    (open ?l - location)
    ; static
    (openable ?l - location)
    ; who acts now, and who is at home (kept for symmetry with the restaurant)
    (acting ?r - robot)
    (present ?r - robot))
  (:functions (distance ?from ?to - location) - number
              (total-cost) - number)

  (:action move
    :parameters (?r - robot ?from ?to - location)
    :precondition (and (acting ?r) (robot-at ?r ?from) (not (= ?from ?to)))
    :effect (and (not (robot-at ?r ?from)) (robot-at ?r ?to)
                 (increase (total-cost) (distance ?from ?to))))

  (:action pick
    :parameters (?r - robot ?i - item ?l - location)
    :precondition (and (acting ?r) (robot-at ?r ?l) (at ?i ?l) (hand-free ?r)
                       (or (not (openable ?l)) (open ?l)))
    :effect (and (holding ?r ?i) (not (at ?i ?l)) (not (hand-free ?r))
                 (increase (total-cost) 10)))

  (:action place
    :parameters (?r - robot ?i - item ?l - location)
    :precondition (and (acting ?r) (robot-at ?r ?l) (holding ?r ?i)
                       (or (not (openable ?l)) (open ?l)))
    :effect (and (at ?i ?l) (hand-free ?r) (not (holding ?r ?i))
                 (increase (total-cost) 10)))

  (:action open
    :parameters (?r - robot ?l - location)
    :precondition (and (acting ?r) (robot-at ?r ?l) (openable ?l) (not (open ?l)))
    :effect (and (open ?l) (increase (total-cost) 10)))

  (:action close
    :parameters (?r - robot ?l - location)
    :precondition (and (acting ?r) (robot-at ?r ?l) (open ?l))
    :effect (and (not (open ?l)) (increase (total-cost) 10))))
