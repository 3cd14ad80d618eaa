" Vim syntax file for pmo (.pmo): Rhai plus units, paths and moves.
" Install: copy (or link) editors/vim/syntax and editors/vim/ftdetect into ~/.vim/ (Neovim:
" ~/.config/nvim/), or add editors/vim to 'runtimepath'. See docs/editors.md.
"
" As pmo's parser does, motion statements are recognised where a statement starts (line start,
" after { ; }) and by their shape, so `line`, `path`, `move`, `speed` used as names stay plain.
" Settings are highlighted only inside their block (`robot`: plane, elbow, joint N { vmax … };
" `card`: dda, axis N { gear … }), profiles and arc words only inside motion statements.
" lang/tests/grammar_words.rs checks that every word lang knows is listed here.
if exists("b:current_syntax")
  finish
endif
let s:cpo_save = &cpo
set cpo&vim
syn case match

" --- Rhai
syn keyword pmoRhai let const fn if else switch while loop for in do until break continue return throw try catch import export as private global
syn keyword pmoBool true false this
syn keyword pmoReserved use case async public package super var protected spawn shared is sync static default thread yield new match await null with void nil module
syn match   pmoFunction "\%(\<fn\s\+\)\@<=\h\w*"
syn keyword pmoValueAtHand here joints

" --- numbers and quantities (a number and its unit, as the lexer folds them: 250 mm, 0.5 rad/s,
" 1 rad/s^2, 30°, 3 m², N·m; `in` is the inch unless an operand follows, as in `3 in list`)
syn match   pmoNumber "\<\d[0-9_]*\%(\.\d[0-9_]*\)\=\%([eE][+-]\=\d\+\)\=\>"
syn match   pmoNumber "\<0[xX][0-9A-Fa-f_]\+\>"
syn match   pmoNumber "\<0[oO][0-7_]\+\>"
syn match   pmoNumber "\<0[bB][01_]\+\>"
syn match   pmoQuantity "\%([[:alnum:]_.)\]]\)\@1<!-\=\d[0-9_]*\%(\.\d[0-9_]*\)\=\%([eE][+-]\=\d\+\)\=[ \t]*\%(\%(mrad\|rad\|deg\|rev\|rpm\|min\|mm\|cm\|um\|µm\|μm\|ms\|us\|µs\|μs\|kg\|Hz\|Nm\|m\|s\|g\|N\|J\|°\)\%([[:alnum:]_°]\)\@!\|in\%([[:alnum:]_°]\)\@!\%(\s*\%([[:alnum:]_"'`(\[]\|#[{"#]\)\)\@!\)\%(\^-\=\d\+\|[⁰¹²³⁴⁵⁶⁷⁸⁹⁻]\+\)\=\%([/*·⋅]\%(mrad\|rad\|deg\|rev\|rpm\|min\|mm\|cm\|um\|µm\|μm\|ms\|us\|µs\|μs\|kg\|Hz\|Nm\|in\|m\|s\|g\|N\|J\|°\)\%([[:alnum:]_°]\)\@!\%(\^-\=\d\+\|[⁰¹²³⁴⁵⁶⁷⁸⁹⁻]\+\)\=\)*"

" --- strings and comments
syn region  pmoString start=+"+ skip=+\\\\\|\\"+ end=+"\|[^\\]$+ contains=pmoEscape
syn region  pmoRawString start=+\z(#\+\)"+ end=+"\z1+
syn region  pmoTemplate start=+`+ skip=+\\`+ end=+`+ contains=pmoInterpolation
syn region  pmoInterpolation matchgroup=pmoInterpolationDelim start=+\${+ end=+}+ contained contains=pmoNumber,pmoString,pmoRhai,pmoBool,pmoValueAtHand
syn match   pmoEscape "\\." contained
syn match   pmoChar "'\%(\\u{\x\+}\|\\.\|[^'\\]\)'"
syn match   pmoComment "//.*$" contains=@Spell
syn region  pmoBlockComment start="/\*" end="\*/" contains=pmoBlockComment,@Spell

syn cluster pmoExpr contains=pmoRhai,pmoBool,pmoReserved,pmoFunction,pmoValueAtHand,pmoNumber,pmoQuantity,pmoString,pmoRawString,pmoTemplate,pmoChar,pmoComment,pmoBlockComment,pmoClosure,pmoBraces

" --- motion statements, where a statement starts, by their shape
syn match   pmoBlock "\%(^\|[{;}]\|\*/\)\s*\zs\<\%(robot\|card\|path\)\>\ze\s\+\h\w*\s*{"
syn match   pmoBlockName "\%(\<\%(robot\|card\|path\)\s\+\)\@<=\h\w*\ze\s*{"
syn match   pmoStatement "\%(^\|[{;}]\|\*/\)\s*\zs\<home\>\ze\s*\%(;\|$\)"
syn region  pmoMotion matchgroup=pmoStatement start="\%(^\|[{;}]\|\*/\)\s*\zs\<\%(line\s\+\%(to\|by\)\|arc\s\+to\)\>" end="\ze[;}]" contains=@pmoExpr,@pmoMotionWords
syn region  pmoMotion matchgroup=pmoStatement start="\%(^\|[{;}]\|\*/\)\s*\zs\<\%(from\|move\|wait\)\>\ze\s*[[:alnum:]_("'`-]" end="\ze[;}]" contains=@pmoExpr,@pmoMotionWords
syn region  pmoMotion matchgroup=pmoStatement start="\%(^\|[{;}]\|\*/\)\s*\zs\<goto\>\%(\s\+by\>\ze\s*[[:alnum:]_("'`-]\)\=" end="\ze[;}]" contains=@pmoExpr,@pmoMotionWords
syn keyword pmoProfile cruise time_optimal constant_energy speed contained
syn match   pmoProfile "\%(\<constant_energy\s\+\)\@<=max\>" contained
syn keyword pmoMotionWord to by radius center via contained
syn keyword pmoDirection cw ccw contained
syn keyword pmoClamp clamp contained
syn keyword pmoBlend blend contained
syn cluster pmoMotionWords contains=pmoProfile,pmoMotionWord,pmoDirection,pmoClamp,pmoBlend
syn match   pmoClosure "|\s*\h\w*\%(\s*,\s*\h\w*\)*\s*|"
syn region  pmoBraces matchgroup=pmoBrace start="{" end="}" transparent contained contains=@pmoExpr,pmoMotion,pmoStatement,pmoBlock,pmoBlockName

" --- settings, only inside their block (and group)
syn region  pmoRobotBody matchgroup=pmoBrace start="\%(\<robot\s\+\h\w*\s*\)\@<={" end="}" transparent contains=@pmoExpr,pmoSettingRobot,pmoGroupRobot,pmoValue,pmoAxisWord,pmoJointBody,pmoDhBody
syn region  pmoJointBody matchgroup=pmoBrace start="\%(\<joint\s*\d\+\s*\)\@<={" end="}" transparent contained contains=@pmoExpr,pmoSettingJoint
syn region  pmoDhBody matchgroup=pmoBrace start="\%(\<dh\s*\d\+\s*\)\@<={" end="}" transparent contained contains=@pmoExpr,pmoSettingDh
syn region  pmoCardBody matchgroup=pmoBrace start="\%(\<card\s\+\h\w*\s*\)\@<={" end="}" transparent contains=@pmoExpr,pmoSettingCard,pmoGroupCard,pmoAxisBody
syn region  pmoAxisBody matchgroup=pmoBrace start="\%(\<axis\s*\d\+\s*\)\@<={" end="}" transparent contained contains=@pmoExpr,pmoSettingAxis
syn keyword pmoSettingRobot plane elbow arm resolution blend home contained
syn keyword pmoGroupRobot joint dh contained
syn keyword pmoSettingJoint vmax amax min max contained
syn keyword pmoSettingDh a d alpha contained
syn keyword pmoSettingCard dda base max_pulses substep_hz dynamics_every friction_smoothing gain_divisor offset_codes dac_full_scale_v dac_bits fv_full_scale_hz fv_filter_s contained
syn keyword pmoGroupCard axis contained
syn keyword pmoSettingAxis joint gear encoder gain velocity_gain velocity_integral_s peak_current bus_voltage torque_constant armature_resistance armature_inductance invert contained
syn keyword pmoValue up down auto left right contained
syn match   pmoAxisWord "\%(\<plane\s\+\)\@<=x\>" contained
" the assignment form: card.axis(2).gain = 16;  robot.elbow = down;
syn match   pmoAssignment "\%(^\|[{;}]\|\*/\)\s*\zs\<\%(robot\|card\)\s*\.\s*\%(\h\w*\s*\%((\s*\d\+\s*)\|\[\s*\d\+\s*\]\)\s*\.\s*\)\=\h\w*\%(\s*\.\s*x\>\)\="
syn match   pmoAssignValue "\%(\<\%(elbow\|arm\)\s*=\s*\)\@<=\<\%(up\|down\|auto\|left\|right\)\>"

hi def link pmoRhai Keyword
hi def link pmoBool Boolean
hi def link pmoReserved Error
hi def link pmoFunction Function
hi def link pmoValueAtHand Special
hi def link pmoNumber Number
hi def link pmoQuantity Float
hi def link pmoString String
hi def link pmoRawString String
hi def link pmoTemplate String
hi def link pmoInterpolationDelim Delimiter
hi def link pmoEscape SpecialChar
hi def link pmoChar Character
hi def link pmoComment Comment
hi def link pmoBlockComment Comment
hi def link pmoBlock Statement
hi def link pmoBlockName Type
hi def link pmoStatement Statement
hi def link pmoProfile Function
hi def link pmoMotionWord Keyword
hi def link pmoDirection Constant
hi def link pmoClamp Keyword
hi def link pmoBlend Keyword
hi def link pmoClosure Special
hi def link pmoBrace Delimiter
hi def link pmoSettingRobot Identifier
hi def link pmoSettingJoint Identifier
hi def link pmoSettingDh Identifier
hi def link pmoSettingCard Identifier
hi def link pmoSettingAxis Identifier
hi def link pmoGroupRobot Structure
hi def link pmoGroupCard Structure
hi def link pmoValue Constant
hi def link pmoAxisWord Constant
hi def link pmoAssignment Identifier
hi def link pmoAssignValue Constant

let b:current_syntax = "pmo"
let &cpo = s:cpo_save
unlet s:cpo_save
