% title: common sense: the original Crafter rules, what an LLM believes about such a game
% env: mars
% learner: hand-written
% source: crafter 1.8.3 data.yaml

% cs_place_on/2: where crafter lets each thing be placed
cs_place_on(furnace,grass).
cs_place_on(furnace,path).
cs_place_on(furnace,sand).
cs_place_on(plant,grass).
cs_place_on(stone,grass).
cs_place_on(stone,lava).
cs_place_on(stone,path).
cs_place_on(stone,sand).
cs_place_on(stone,water).
cs_place_on(table,grass).
cs_place_on(table,path).
cs_place_on(table,sand).

% r_cs_collect_coal_needs_wood_pickaxe: collecting coal needs 1 wood_pickaxe
fails(r_cs_collect_coal_needs_wood_pickaxe,T) :- occurs(T,collect(coal)), count(T,wood_pickaxe,N), N < 1.

% r_cs_collect_diamond_needs_iron_pickaxe: collecting diamond needs 1 iron_pickaxe
fails(r_cs_collect_diamond_needs_iron_pickaxe,T) :- occurs(T,collect(diamond)), count(T,iron_pickaxe,N), N < 1.

% r_cs_collect_furnace: furnace cannot be collected
fails(r_cs_collect_furnace,T) :- occurs(T,collect(furnace)).

% r_cs_collect_iron_needs_stone_pickaxe: collecting iron needs 1 stone_pickaxe
fails(r_cs_collect_iron_needs_stone_pickaxe,T) :- occurs(T,collect(iron)), count(T,stone_pickaxe,N), N < 1.

% r_cs_collect_lava: lava cannot be collected
fails(r_cs_collect_lava,T) :- occurs(T,collect(lava)).

% r_cs_collect_path: path cannot be collected
fails(r_cs_collect_path,T) :- occurs(T,collect(path)).

% r_cs_collect_sand: sand cannot be collected
fails(r_cs_collect_sand,T) :- occurs(T,collect(sand)).

% r_cs_collect_stone_needs_wood_pickaxe: collecting stone needs 1 wood_pickaxe
fails(r_cs_collect_stone_needs_wood_pickaxe,T) :- occurs(T,collect(stone)), count(T,wood_pickaxe,N), N < 1.

% r_cs_collect_table: table cannot be collected
fails(r_cs_collect_table,T) :- occurs(T,collect(table)).

% r_cs_drink_only_water: only water can be drunk
fails(r_cs_drink_only_water,T) :- occurs(T,drink(M)), M != water.

% r_cs_eat_skeleton: a skeleton cannot be eaten
fails(r_cs_eat_skeleton,T) :- occurs(T,eat(skeleton)).

% r_cs_eat_unripe_plant: only a ripe plant can be eaten
fails(r_cs_eat_unripe_plant,T) :- occurs(T,eat(plant)), not holds(T,facing(ripe_plant)).

% r_cs_eat_zombie: a zombie cannot be eaten
fails(r_cs_eat_zombie,T) :- occurs(T,eat(zombie)).

% r_cs_go_to_unreachable: one cannot go to what is not known to be reachable
fails(r_cs_go_to_unreachable,T) :- occurs(T,go_to(X)), not holds(T,reachable(X)).

% r_cs_make_iron_pickaxe_near_furnace: making a iron_pickaxe needs a furnace nearby
fails(r_cs_make_iron_pickaxe_near_furnace,T) :- occurs(T,make(iron_pickaxe)), not holds(T,near(furnace)).

% r_cs_make_iron_pickaxe_near_table: making a iron_pickaxe needs a table nearby
fails(r_cs_make_iron_pickaxe_near_table,T) :- occurs(T,make(iron_pickaxe)), not holds(T,near(table)).

% r_cs_make_iron_pickaxe_needs_coal: making a iron_pickaxe needs 1 coal
fails(r_cs_make_iron_pickaxe_needs_coal,T) :- occurs(T,make(iron_pickaxe)), count(T,coal,N), N < 1.

% r_cs_make_iron_pickaxe_needs_iron: making a iron_pickaxe needs 1 iron
fails(r_cs_make_iron_pickaxe_needs_iron,T) :- occurs(T,make(iron_pickaxe)), count(T,iron,N), N < 1.

% r_cs_make_iron_pickaxe_needs_wood: making a iron_pickaxe needs 1 wood
fails(r_cs_make_iron_pickaxe_needs_wood,T) :- occurs(T,make(iron_pickaxe)), count(T,wood,N), N < 1.

% r_cs_make_iron_sword_near_furnace: making a iron_sword needs a furnace nearby
fails(r_cs_make_iron_sword_near_furnace,T) :- occurs(T,make(iron_sword)), not holds(T,near(furnace)).

% r_cs_make_iron_sword_near_table: making a iron_sword needs a table nearby
fails(r_cs_make_iron_sword_near_table,T) :- occurs(T,make(iron_sword)), not holds(T,near(table)).

% r_cs_make_iron_sword_needs_coal: making a iron_sword needs 1 coal
fails(r_cs_make_iron_sword_needs_coal,T) :- occurs(T,make(iron_sword)), count(T,coal,N), N < 1.

% r_cs_make_iron_sword_needs_iron: making a iron_sword needs 1 iron
fails(r_cs_make_iron_sword_needs_iron,T) :- occurs(T,make(iron_sword)), count(T,iron,N), N < 1.

% r_cs_make_iron_sword_needs_wood: making a iron_sword needs 1 wood
fails(r_cs_make_iron_sword_needs_wood,T) :- occurs(T,make(iron_sword)), count(T,wood,N), N < 1.

% r_cs_make_stone_pickaxe_near_table: making a stone_pickaxe needs a table nearby
fails(r_cs_make_stone_pickaxe_near_table,T) :- occurs(T,make(stone_pickaxe)), not holds(T,near(table)).

% r_cs_make_stone_pickaxe_needs_stone: making a stone_pickaxe needs 1 stone
fails(r_cs_make_stone_pickaxe_needs_stone,T) :- occurs(T,make(stone_pickaxe)), count(T,stone,N), N < 1.

% r_cs_make_stone_pickaxe_needs_wood: making a stone_pickaxe needs 1 wood
fails(r_cs_make_stone_pickaxe_needs_wood,T) :- occurs(T,make(stone_pickaxe)), count(T,wood,N), N < 1.

% r_cs_make_stone_sword_near_table: making a stone_sword needs a table nearby
fails(r_cs_make_stone_sword_near_table,T) :- occurs(T,make(stone_sword)), not holds(T,near(table)).

% r_cs_make_stone_sword_needs_stone: making a stone_sword needs 1 stone
fails(r_cs_make_stone_sword_needs_stone,T) :- occurs(T,make(stone_sword)), count(T,stone,N), N < 1.

% r_cs_make_stone_sword_needs_wood: making a stone_sword needs 1 wood
fails(r_cs_make_stone_sword_needs_wood,T) :- occurs(T,make(stone_sword)), count(T,wood,N), N < 1.

% r_cs_make_wood_pickaxe_near_table: making a wood_pickaxe needs a table nearby
fails(r_cs_make_wood_pickaxe_near_table,T) :- occurs(T,make(wood_pickaxe)), not holds(T,near(table)).

% r_cs_make_wood_pickaxe_needs_wood: making a wood_pickaxe needs 1 wood
fails(r_cs_make_wood_pickaxe_needs_wood,T) :- occurs(T,make(wood_pickaxe)), count(T,wood,N), N < 1.

% r_cs_make_wood_sword_near_table: making a wood_sword needs a table nearby
fails(r_cs_make_wood_sword_near_table,T) :- occurs(T,make(wood_sword)), not holds(T,near(table)).

% r_cs_make_wood_sword_needs_wood: making a wood_sword needs 1 wood
fails(r_cs_make_wood_sword_needs_wood,T) :- occurs(T,make(wood_sword)), count(T,wood,N), N < 1.

% r_cs_place_furnace_needs_stone: placing a furnace needs 4 stone
fails(r_cs_place_furnace_needs_stone,T) :- occurs(T,place(furnace)), count(T,stone,N), N < 4.

% r_cs_place_furnace_where: a furnace can only be placed on grass, sand, path
fails(r_cs_place_furnace_where,T) :- occurs(T,place(furnace)), holds(T,facing(M)), not cs_place_on(furnace,M).

% r_cs_place_plant_needs_sapling: placing a plant needs 1 sapling
fails(r_cs_place_plant_needs_sapling,T) :- occurs(T,place(plant)), count(T,sapling,N), N < 1.

% r_cs_place_plant_where: a plant can only be placed on grass
fails(r_cs_place_plant_where,T) :- occurs(T,place(plant)), holds(T,facing(M)), not cs_place_on(plant,M).

% r_cs_place_stone_needs_stone: placing a stone needs 1 stone
fails(r_cs_place_stone_needs_stone,T) :- occurs(T,place(stone)), count(T,stone,N), N < 1.

% r_cs_place_stone_where: a stone can only be placed on grass, sand, path, water, lava
fails(r_cs_place_stone_where,T) :- occurs(T,place(stone)), holds(T,facing(M)), not cs_place_on(stone,M).

% r_cs_place_table_needs_wood: placing a table needs 2 wood
fails(r_cs_place_table_needs_wood,T) :- occurs(T,place(table)), count(T,wood,N), N < 2.

% r_cs_place_table_where: a table can only be placed on grass, sand, path
fails(r_cs_place_table_where,T) :- occurs(T,place(table)), holds(T,facing(M)), not cs_place_on(table,M).

% r_cs_shelter_day: there is no night to shelter from in daylight
fails(r_cs_shelter_day,T) :- occurs(T,shelter), not holds(T,night).

% r_cs_sleep_rested: sleeping is refused at full energy
fails(r_cs_sleep_rested,T) :- occurs(T,sleep), count(T,energy,N), N >= 9.

% r_cs_collect_coal_gives_coal: collecting coal gives 1 coal
effect(r_cs_collect_coal_gives_coal,T,gained(coal,1)) :- occurs(T,collect(coal)), count(T,coal,N), N < 9, not failed(T).

% r_cs_collect_diamond_gives_diamond: collecting diamond gives 1 diamond
effect(r_cs_collect_diamond_gives_diamond,T,gained(diamond,1)) :- occurs(T,collect(diamond)), count(T,diamond,N), N < 9, not failed(T).

% r_cs_collect_iron_gives_iron: collecting iron gives 1 iron
effect(r_cs_collect_iron_gives_iron,T,gained(iron,1)) :- occurs(T,collect(iron)), count(T,iron,N), N < 9, not failed(T).

% r_cs_collect_stone_gives_stone: collecting stone gives 1 stone
effect(r_cs_collect_stone_gives_stone,T,gained(stone,1)) :- occurs(T,collect(stone)), count(T,stone,N), N < 9, not failed(T).

% r_cs_collect_tree_gives_wood: collecting tree gives 1 wood
effect(r_cs_collect_tree_gives_wood,T,gained(wood,1)) :- occurs(T,collect(tree)), count(T,wood,N), N < 9, not failed(T).

% r_cs_make_iron_pickaxe_gives: making a iron_pickaxe gives 1 iron_pickaxe
effect(r_cs_make_iron_pickaxe_gives,T,gained(iron_pickaxe,1)) :- occurs(T,make(iron_pickaxe)), count(T,iron_pickaxe,N), N < 9, not failed(T).

% r_cs_make_iron_pickaxe_uses_coal: making a iron_pickaxe uses 1 coal
effect(r_cs_make_iron_pickaxe_uses_coal,T,lost(coal,1)) :- occurs(T,make(iron_pickaxe)), not failed(T).

% r_cs_make_iron_pickaxe_uses_iron: making a iron_pickaxe uses 1 iron
effect(r_cs_make_iron_pickaxe_uses_iron,T,lost(iron,1)) :- occurs(T,make(iron_pickaxe)), not failed(T).

% r_cs_make_iron_pickaxe_uses_wood: making a iron_pickaxe uses 1 wood
effect(r_cs_make_iron_pickaxe_uses_wood,T,lost(wood,1)) :- occurs(T,make(iron_pickaxe)), not failed(T).

% r_cs_make_iron_sword_gives: making a iron_sword gives 1 iron_sword
effect(r_cs_make_iron_sword_gives,T,gained(iron_sword,1)) :- occurs(T,make(iron_sword)), count(T,iron_sword,N), N < 9, not failed(T).

% r_cs_make_iron_sword_uses_coal: making a iron_sword uses 1 coal
effect(r_cs_make_iron_sword_uses_coal,T,lost(coal,1)) :- occurs(T,make(iron_sword)), not failed(T).

% r_cs_make_iron_sword_uses_iron: making a iron_sword uses 1 iron
effect(r_cs_make_iron_sword_uses_iron,T,lost(iron,1)) :- occurs(T,make(iron_sword)), not failed(T).

% r_cs_make_iron_sword_uses_wood: making a iron_sword uses 1 wood
effect(r_cs_make_iron_sword_uses_wood,T,lost(wood,1)) :- occurs(T,make(iron_sword)), not failed(T).

% r_cs_make_stone_pickaxe_gives: making a stone_pickaxe gives 1 stone_pickaxe
effect(r_cs_make_stone_pickaxe_gives,T,gained(stone_pickaxe,1)) :- occurs(T,make(stone_pickaxe)), count(T,stone_pickaxe,N), N < 9, not failed(T).

% r_cs_make_stone_pickaxe_uses_stone: making a stone_pickaxe uses 1 stone
effect(r_cs_make_stone_pickaxe_uses_stone,T,lost(stone,1)) :- occurs(T,make(stone_pickaxe)), not failed(T).

% r_cs_make_stone_pickaxe_uses_wood: making a stone_pickaxe uses 1 wood
effect(r_cs_make_stone_pickaxe_uses_wood,T,lost(wood,1)) :- occurs(T,make(stone_pickaxe)), not failed(T).

% r_cs_make_stone_sword_gives: making a stone_sword gives 1 stone_sword
effect(r_cs_make_stone_sword_gives,T,gained(stone_sword,1)) :- occurs(T,make(stone_sword)), count(T,stone_sword,N), N < 9, not failed(T).

% r_cs_make_stone_sword_uses_stone: making a stone_sword uses 1 stone
effect(r_cs_make_stone_sword_uses_stone,T,lost(stone,1)) :- occurs(T,make(stone_sword)), not failed(T).

% r_cs_make_stone_sword_uses_wood: making a stone_sword uses 1 wood
effect(r_cs_make_stone_sword_uses_wood,T,lost(wood,1)) :- occurs(T,make(stone_sword)), not failed(T).

% r_cs_make_wood_pickaxe_gives: making a wood_pickaxe gives 1 wood_pickaxe
effect(r_cs_make_wood_pickaxe_gives,T,gained(wood_pickaxe,1)) :- occurs(T,make(wood_pickaxe)), count(T,wood_pickaxe,N), N < 9, not failed(T).

% r_cs_make_wood_pickaxe_uses_wood: making a wood_pickaxe uses 1 wood
effect(r_cs_make_wood_pickaxe_uses_wood,T,lost(wood,1)) :- occurs(T,make(wood_pickaxe)), not failed(T).

% r_cs_make_wood_sword_gives: making a wood_sword gives 1 wood_sword
effect(r_cs_make_wood_sword_gives,T,gained(wood_sword,1)) :- occurs(T,make(wood_sword)), count(T,wood_sword,N), N < 9, not failed(T).

% r_cs_make_wood_sword_uses_wood: making a wood_sword uses 1 wood
effect(r_cs_make_wood_sword_uses_wood,T,lost(wood,1)) :- occurs(T,make(wood_sword)), not failed(T).

% r_cs_place_furnace_uses_stone: placing a furnace uses 4 stone
effect(r_cs_place_furnace_uses_stone,T,lost(stone,4)) :- occurs(T,place(furnace)), not failed(T).

% r_cs_place_plant_uses_sapling: placing a plant uses 1 sapling
effect(r_cs_place_plant_uses_sapling,T,lost(sapling,1)) :- occurs(T,place(plant)), not failed(T).

% r_cs_place_stone_uses_stone: placing a stone uses 1 stone
effect(r_cs_place_stone_uses_stone,T,lost(stone,1)) :- occurs(T,place(stone)), not failed(T).

% r_cs_place_table_uses_wood: placing a table uses 2 wood
effect(r_cs_place_table_uses_wood,T,lost(wood,2)) :- occurs(T,place(table)), not failed(T).

% r_cs_collect_coal_leaves_path: collecting coal leaves path in front unless a creature steps in (p 0.9)
may(r_cs_collect_coal_leaves_path,T,becomes(facing(path))) :- occurs(T,collect(coal)), not failed(T).

% r_cs_collect_diamond_leaves_path: collecting diamond leaves path in front unless a creature steps in (p 0.9)
may(r_cs_collect_diamond_leaves_path,T,becomes(facing(path))) :- occurs(T,collect(diamond)), not failed(T).

% r_cs_collect_grass_may_give_sapling: collecting grass sometimes gives 1 sapling (p 0.1)
may(r_cs_collect_grass_may_give_sapling,T,gained(sapling,1)) :- occurs(T,collect(grass)), not failed(T).

% r_cs_collect_iron_leaves_path: collecting iron leaves path in front unless a creature steps in (p 0.9)
may(r_cs_collect_iron_leaves_path,T,becomes(facing(path))) :- occurs(T,collect(iron)), not failed(T).

% r_cs_collect_stone_leaves_path: collecting stone leaves path in front unless a creature steps in (p 0.9)
may(r_cs_collect_stone_leaves_path,T,becomes(facing(path))) :- occurs(T,collect(stone)), not failed(T).

% r_cs_collect_tree_leaves_grass: collecting tree leaves grass in front unless a creature steps in (p 0.9)
may(r_cs_collect_tree_leaves_grass,T,becomes(facing(grass))) :- occurs(T,collect(tree)), not failed(T).

% r_cs_collect_water_gives_drink: collecting water gives drink
may(r_cs_collect_water_gives_drink,T,gained(drink,1)) :- occurs(T,collect(water)), not failed(T).

% r_cs_drink_water_gives_drink: drinking water gives drink
may(r_cs_drink_water_gives_drink,T,gained(drink,1)) :- occurs(T,drink(water)), not failed(T).

% r_cs_eat_cow_gives_food: eating a cow gives food
may(r_cs_eat_cow_gives_food,T,gained(food,6)) :- occurs(T,eat(cow)), not failed(T).

% r_cs_eat_plant_gives_food: eating a ripe plant gives food
may(r_cs_eat_plant_gives_food,T,gained(food,4)) :- occurs(T,eat(plant)), not failed(T).

% r_cs_place_furnace_faced: a placed furnace is what one faces (p 0.9)
may(r_cs_place_furnace_faced,T,becomes(facing(furnace))) :- occurs(T,place(furnace)), not failed(T).

% r_cs_place_furnace_in_front: a placed furnace stands in front, so it is near (p 0.9)
may(r_cs_place_furnace_in_front,T,becomes(near(furnace))) :- occurs(T,place(furnace)), not failed(T).

% r_cs_place_table_faced: a placed table is what one faces (p 0.9)
may(r_cs_place_table_faced,T,becomes(facing(table))) :- occurs(T,place(table)), not failed(T).

% r_cs_place_table_in_front: a placed table stands in front, so it is near (p 0.9)
may(r_cs_place_table_in_front,T,becomes(near(table))) :- occurs(T,place(table)), not failed(T).
