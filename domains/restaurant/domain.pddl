; The restaurant of "Courteous Anticipation" (Talukder et al.), as Courtesy builds it.
;
; Three robots with distinct capabilities share a kitchen and a dining room:
;   cook    - tall and heat-proof: the only one who reaches the stove and cooks;
;   server  - tall: the only one who reaches the dining tables and restocks food;
;   cleaner - short, with a scrubber: the only one who washes; cannot reach high places.
; Who reaches where is given per problem by (can-reach ?r ?l); capabilities by can-cook,
; can-wash and can-restock.
;
; One robot acts at a time, (acting ?r). When its task needs a step it cannot do (reach an item,
; wash, restock, cook), an idle robot that is present, (present ?h), can be called to do that
; one step: the help-* actions, at 100 s each.
;
; Between two tasks the diners eat, which no action here models (the planner of one task never
; plans it; Courtesy applies it to the state a task leaves, and an exported problem starts from
; the state after it): every item that holds food is emptied - (contains ?i ?f) and (cooked ?i)
; removed - and made (dirty ?i), where it stands. So a task that makes or serves food is real
; work each time, and leaves washing and restocking behind.
;
; Acting on an item at a place (pick, place, pour, plate) needs the robot to reach that place.
; Costs are tenths of a second: move = travel time between the two fixtures, other actions 1 s,
; help 100 s.
(define (domain restaurant)
  (:requirements :strips :typing :negative-preconditions :equality :conditional-effects
                 :existential-preconditions :universal-preconditions :disjunctive-preconditions
                 :action-costs)
  (:types robot location item food - object
          pan dish box - item
          bowl mug - dish)
  (:predicates
    (robot-at ?r - robot ?l - location)
    (at ?i - item ?l - location)
    (holding ?r - robot ?i - item)
    (hand-free ?r - robot)
    (dirty ?i - item)
    (contains ?i - item ?f - food)
    (cooked ?i - item)
    (empty ?b - box)
    (occupied ?l - location)
    ; static: the world's layout and the robots' capabilities
    (box-of ?b - box ?f - food)
    (needs-cooking ?f - food)
    (slot ?l - location)
    (stove ?l - location)
    (sink ?l - location)
    (pantry ?l - location)
    (dining ?l - location)
    (can-reach ?r - robot ?l - location)
    (can-cook ?r - robot)
    (can-wash ?r - robot)
    (can-restock ?r - robot)
    ; who acts now, and who is in the restaurant to help
    (acting ?r - robot)
    (present ?r - robot))
  (:functions (distance ?from ?to - location) - number
              (total-cost) - number)

  (:action move
    :parameters (?r - robot ?from ?to - location)
    :precondition (and (acting ?r) (robot-at ?r ?from) (not (= ?from ?to)))
    :effect (and (not (robot-at ?r ?from)) (robot-at ?r ?to)
                 (increase (total-cost) (distance ?from ?to))))

  ; Taking a dish from a dining table clears it: the diners have eaten, the dish is dirty.
; (Written forall-over-when, not when-over-forall, which Fast Downward's translator refuses.)
  (:action pick
    :parameters (?r - robot ?i - item ?l - location)
    :precondition (and (acting ?r) (robot-at ?r ?l) (can-reach ?r ?l) (at ?i ?l) (hand-free ?r))
    :effect (and (holding ?r ?i) (not (at ?i ?l)) (not (hand-free ?r))
                 (when (slot ?l) (not (occupied ?l)))
                 (when (dining ?l) (dirty ?i))
                 (forall (?f - food) (when (dining ?l) (not (contains ?i ?f))))
                 (increase (total-cost) 10)))

  (:action place
    :parameters (?r - robot ?i - item ?l - location)
    :precondition (and (acting ?r) (robot-at ?r ?l) (can-reach ?r ?l) (holding ?r ?i)
                       (not (occupied ?l)))
    :effect (and (at ?i ?l) (hand-free ?r) (not (holding ?r ?i))
                 (when (slot ?l) (occupied ?l))
                 (increase (total-cost) 10)))

  ; Raw food goes into a clean pan; a box holds one serving and is then empty.
  (:action pour-into-pan
    :parameters (?r - robot ?b - box ?f - food ?p - pan ?l - location)
    :precondition (and (acting ?r) (holding ?r ?b) (box-of ?b ?f) (not (empty ?b)) (needs-cooking ?f)
                       (robot-at ?r ?l) (can-reach ?r ?l) (at ?p ?l) (not (dirty ?p)) (not (contains ?p ?f)))
    :effect (and (contains ?p ?f) (empty ?b) (increase (total-cost) 10)))

  ; Sauce, milk and coffee go straight into a clean dish.
  (:action pour-into-dish
    :parameters (?r - robot ?b - box ?f - food ?d - dish ?l - location)
    :precondition (and (acting ?r) (holding ?r ?b) (box-of ?b ?f) (not (empty ?b)) (not (needs-cooking ?f))
                       (robot-at ?r ?l) (can-reach ?r ?l) (at ?d ?l) (not (dirty ?d)) (not (contains ?d ?f)))
    :effect (and (contains ?d ?f) (empty ?b) (increase (total-cost) 10)))

  (:action cook
    :parameters (?r - robot ?p - pan ?f - food ?l - location)
    :precondition (and (acting ?r) (can-cook ?r) (stove ?l) (robot-at ?r ?l) (at ?p ?l)
                       (contains ?p ?f) (needs-cooking ?f) (not (cooked ?p)))
    :effect (and (cooked ?p) (dirty ?p) (increase (total-cost) 10)))

  ; Cooked food from the pan in hand into a clean dish.
  (:action plate
    :parameters (?r - robot ?p - pan ?f - food ?d - dish ?l - location)
    :precondition (and (acting ?r) (holding ?r ?p) (cooked ?p) (contains ?p ?f)
                       (robot-at ?r ?l) (can-reach ?r ?l) (at ?d ?l) (not (dirty ?d)) (not (contains ?d ?f)))
    :effect (and (contains ?d ?f) (not (contains ?p ?f)) (not (cooked ?p))
                 (increase (total-cost) 10)))

  (:action wash
    :parameters (?r - robot ?i - item ?l - location)
    :precondition (and (acting ?r) (can-wash ?r) (sink ?l) (robot-at ?r ?l) (holding ?r ?i) (dirty ?i))
    :effect (and (not (dirty ?i)) (not (cooked ?i)) (forall (?f - food) (not (contains ?i ?f)))
                 (increase (total-cost) 10)))

  (:action restock
    :parameters (?r - robot ?b - box ?l - location)
    :precondition (and (acting ?r) (can-restock ?r) (pantry ?l) (robot-at ?r ?l) (holding ?r ?b) (empty ?b))
    :effect (and (not (empty ?b)) (increase (total-cost) 10)))

  ; --- help: an idle robot that is present does one step the acting robot cannot do ---

  (:action help-pick
    :parameters (?h ?r - robot ?i - item ?l - location)
    :precondition (and (acting ?r) (present ?h) (not (= ?h ?r)) (at ?i ?l) (can-reach ?h ?l)
                       (not (can-reach ?r ?l)) (hand-free ?r))
    :effect (and (holding ?r ?i) (not (at ?i ?l)) (not (hand-free ?r))
                 (when (slot ?l) (not (occupied ?l)))
                 (when (dining ?l) (dirty ?i))
                 (forall (?f - food) (when (dining ?l) (not (contains ?i ?f))))
                 (increase (total-cost) 1000)))

  (:action help-wash
    :parameters (?h ?r - robot ?i - item)
    :precondition (and (acting ?r) (present ?h) (not (= ?h ?r)) (can-wash ?h) (holding ?r ?i) (dirty ?i))
    :effect (and (not (dirty ?i)) (not (cooked ?i)) (forall (?f - food) (not (contains ?i ?f)))
                 (increase (total-cost) 1000)))

  (:action help-restock
    :parameters (?h ?r - robot ?b - box)
    :precondition (and (acting ?r) (present ?h) (not (= ?h ?r)) (can-restock ?h) (holding ?r ?b) (empty ?b))
    :effect (and (not (empty ?b)) (increase (total-cost) 1000)))

  (:action help-cook
    :parameters (?h ?r - robot ?p - pan ?f - food)
    :precondition (and (acting ?r) (present ?h) (not (= ?h ?r)) (can-cook ?h) (holding ?r ?p)
                       (contains ?p ?f) (needs-cooking ?f) (not (cooked ?p)))
    :effect (and (cooked ?p) (dirty ?p) (increase (total-cost) 1000))))
