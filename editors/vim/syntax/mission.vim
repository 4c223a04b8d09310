" Vim syntax file
" Language:	mission (the .mission files of missionc)
" The keywords are the `keyword` rule of grammar/mission.pest, in the classes of
" src/check/schema.rs; the units are those of src/units.rs. editors/vscode's `npm test` checks
" both lists against those files, and runs Vim on the example missions.
" Known limits: a keyword glued to a number (`1.4in`) is not highlighted, and a keyword used as
" a factor of a compound unit (`M/s`, an unknown unit) is highlighted as the keyword.

if exists("b:current_syntax")
  finish
endif

let s:cpo_save = &cpo
set cpo&vim

syn case match
syn iskeyword a-z,A-Z,48-57,_

" Items: `mission` and the items of the mission, wind, obstacles and track blocks.
syn keyword missionItem base box clearance control cylinder gust initial inspect limits line
      \ mission obstacles origin planner steady supervise survey track turn vehicle venturi
      \ waypoint wind
" Fields of block items and keys of clauses.
syn keyword missionField M Q R_scale accel added_mass_coefficients alt arm arrival_tolerance
      \ at attack attack_rate bank bank_rate center climb_rate drag_coefficient dwell endurance
      \ face factor for fov from heading height in inertia intervals lat law lift_coefficient lon
      \ mass of operating_point overlap path_angle period point_tolerance position_tolerance
      \ radius reserve routing_time seed spacing speed standoff
      \ thrust thrust_rate trajectory turn_rate turnaround volume
syn keyword missionVehicle airship point_mass quadrotor
syn keyword missionController rclf
syn keyword missionChoice bottom east fast north optimal product south thesis top west
syn keyword missionFunction diag

" Numbers: `3`, `-0.35`, `.5`, `+10`, `1e4`, `2.5E-3`; not inside a word.
syn match missionNumber "\w\@<![+-]\=\%(\d\+\%(\.\d\+\)\=\|\.\d\+\)\%([eE][+-]\=\d\+\)\="

" A unit factor follows a number or a vector's `)` (spaces allowed), or a `*` or `/` of a unit.
let s:units = 'Hz\|N\|cm\|deg\|ft\|g\|h\|kg\|km\|kn\|m\|min\|mm\|ms\|rad\|s'
exe 'syn match missionUnit "\%(\%(\d\|)\)\s*\|[*/]\)\@<=\%(' . s:units . '\)\>"'
unlet s:units

syn match missionRange "\.\."

" Names: one line, `\"` and `\\` are the only escapes.
syn region missionString start=+"+ skip=+\\.+ end=+"+ end=+$+ oneline
      \ contains=missionBadEscape,missionEscape
syn match missionBadEscape +\\[^\\"]\=+ contained
syn match missionEscape +\\[\\"]+ contained

syn match missionComment "//.*$" contains=@Spell

hi def link missionItem       Statement
hi def link missionField      Identifier
hi def link missionVehicle    Type
hi def link missionController Type
hi def link missionChoice     Constant
hi def link missionFunction   Function
hi def link missionNumber     Number
hi def link missionUnit       Special
hi def link missionRange      Operator
hi def link missionString     String
hi def link missionEscape     SpecialChar
hi def link missionBadEscape  Error
hi def link missionComment    Comment

let b:current_syntax = "mission"

let &cpo = s:cpo_save
unlet s:cpo_save
