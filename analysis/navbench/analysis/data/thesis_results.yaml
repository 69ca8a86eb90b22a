# The thesis's published numbers, as navbench's compare-thesis reads them.
# Source: shared/seed thesis (UFPE / RobôCIn, 2024), chapter 4 (Table 1) and chapter 5
# (Tables 2, 3, 4), transcribed cell by cell; "table" and "row" name where each value is
# printed (Tables 2 and 3: the row is the scenario's label under `scenarios` and the
# strategy; Table 4: the strategy). Units: s, m, m/s; "std" is the thesis's "s" (standard
# deviation) column. Checked cell by cell against the seed text (every value, 0
# mismatches; the check is in docs/metrics.md, "The thesis's numbers").
source: "Navigation strategies for RoboCup SSL robots (thesis, UFPE / RobôCIn, 2024)"
scenarios:
  simple_scene1: "Movimentação Simples (Cena 1)"
  simple_scene2: "Movimentação Simples (Cena 2)"
  simple_scene3: "Movimentação Simples (Cena 3)"
  redirected_scene1: "Movimentação Redirecionada (Cena 1)"
  redirected_scene2: "Movimentação Redirecionada (Cena 2)"
  redirected_scene3: "Movimentação Redirecionada (Cena 3)"
  marking: "Marcação em Torno da Área do Goleiro"

table1:  # Tabela 1, 3105 navigations of the RoboCup 2023 and LARC 2023 finals
  total_time_s: {mean: 3.95, std: 4.05, row: "Tempo de Execução Total, até a Finalização (S)"}
  change_to_finish_s: {mean: 0.35, std: 0.43, row: "Tempo de Execução do Estado \"Change Target\" até a Finalização (S)"}
  completion_at_change: {mean: 0.89, std: 0.13, row: "Taxa de Conclusão até Objetivo ao entrar no Estado \"Change Target\" (%)"}
  distance_at_start_m: {mean: 0.75, std: 1.25, row: "Distância para o Objetivo no Estado de \"Start\" (M)"}
  distance_leaving_change_m: {mean: 1.47, std: 1.43, row: "Distância para o Objetivo ao sair do Estado \"Change Target\" (M)"}
  time_to_first_change_s: {mean: 0.06, std: 0.12, row: "Tempo para a Primeira Passagem pelo Estado \"Change Target\" (S)"}
  time_between_changes_s: {mean: 0.10, std: 0.17, row: "Tempo entre as Passagens pelo Estado \"Change Target\" (S)"}
  number_of_changes: {mean: 24, std: 28, row: "Quantidade de Passagens pelo Estado \"Change Target\""}

table2:  # Tabela 2: dispersion, average speed (m/s), total time (s); mean and std
  simple_scene1:
    vg: {dispersion: [8.63, 2.3], avg_speed_mps: [0.49, 0.25], total_time_s: [1.49, 0.70]}
    tbb: {dispersion: [10.71, 3.64], avg_speed_mps: [0.49, 0.22], total_time_s: [1.42, 0.82]}
    tbbes: {dispersion: [5.71, 1.3], avg_speed_mps: [0.64, 0.29], total_time_s: [1.09, 0.51]}
  simple_scene2:
    vg: {dispersion: [4.29, 1.22], avg_speed_mps: [0.57, 0.3], total_time_s: [1.77, 0.9]}
    tbb: {dispersion: [11.06, 3.66], avg_speed_mps: [0.52, 0.23], total_time_s: [1.65, 0.88]}
    tbbes: {dispersion: [5.63, 1.06], avg_speed_mps: [0.66, 0.32], total_time_s: [1.27, 0.68]}
  simple_scene3:
    vg: {dispersion: [4.39, 2.18], avg_speed_mps: [0.47, 0.25], total_time_s: [1.93, 1.24]}
    tbb: {dispersion: [9.13, 3.09], avg_speed_mps: [0.45, 0.22], total_time_s: [1.72, 1.02]}
    tbbes: {dispersion: [5.21, 1.55], avg_speed_mps: [0.54, 0.3], total_time_s: [1.33, 0.85]}
  redirected_scene1:
    vg: {dispersion: [7.9, 1.61], avg_speed_mps: [0.89, 0.20], total_time_s: [9.15, 5.9]}
    tbb: {dispersion: [13.5, 2.06], avg_speed_mps: [0.81, 0.13], total_time_s: [11.38, 8.8]}
    tbbes: {dispersion: [8.96, 1.1], avg_speed_mps: [1.08, 0.23], total_time_s: [7.26, 5.38]}
  redirected_scene2:
    vg: {dispersion: [3.12, 1.84], avg_speed_mps: [0.735, 0.19], total_time_s: [9.88, 8.81]}
    tbb: {dispersion: [11.94, 2.39], avg_speed_mps: [0.73, 0.2], total_time_s: [12.05, 11.47]}
    tbbes: {dispersion: [8.0, 1.1], avg_speed_mps: [1.02, 0.28], total_time_s: [7.9, 6.8]}
  redirected_scene3:
    vg: {dispersion: [3.69, 0.87], avg_speed_mps: [0.82, 0.23], total_time_s: [8.21, 7.57]}
    tbb: {dispersion: [11.94, 1.91], avg_speed_mps: [0.75, 0.14], total_time_s: [11.78, 10.31]}
    tbbes: {dispersion: [7.79, 1.21], avg_speed_mps: [1.05, 0.19], total_time_s: [8.45, 6.39]}
  marking:
    vg: {dispersion: [6.84, 4.45], avg_speed_mps: [0.57, 0.19], total_time_s: [3.25, 2.3]}
    tbb: {dispersion: [15.09, 7.81], avg_speed_mps: [0.41, 0.18], total_time_s: [2.39, 2.37]}
    tbbes: {dispersion: [12.88, 8.8], avg_speed_mps: [0.48, 0.22], total_time_s: [1.95, 1.9]}

table3:  # Tabela 3: RMSE position in time (m), RMSE estimated time (s); mean and std
  simple_scene1:
    tbb: {rmse_position_m: [0.042, 0.01], rmse_time_s: [0.005, 0.006]}
    tbbes: {rmse_position_m: [0.06, 0.01], rmse_time_s: [0.007, 0.009]}
  simple_scene2:
    tbb: {rmse_position_m: [0.047, 0.016], rmse_time_s: [0.005, 0.004]}
    tbbes: {rmse_position_m: [0.063, 0.022], rmse_time_s: [0.01, 0.014]}
  simple_scene3:
    tbb: {rmse_position_m: [0.043, 0.014], rmse_time_s: [0.01, 0.01]}
    tbbes: {rmse_position_m: [0.05, 0.02], rmse_time_s: [0.016, 0.021]}
  redirected_scene1:
    tbb: {rmse_position_m: [0.07, 0.01], rmse_time_s: [0.013, 0.003]}
    tbbes: {rmse_position_m: [0.1, 0.026], rmse_time_s: [0.016, 0.007]}
  redirected_scene2:
    tbb: {rmse_position_m: [0.062, 0.018], rmse_time_s: [0.019, 0.015]}
    tbbes: {rmse_position_m: [0.09, 0.03], rmse_time_s: [0.02, 0.01]}
  redirected_scene3:
    tbb: {rmse_position_m: [0.064, 0.012], rmse_time_s: [0.016, 0.005]}
    tbbes: {rmse_position_m: [0.09, 0.02], rmse_time_s: [0.02, 0.01]}
  marking:
    tbb: {rmse_position_m: [0.038, 0.012], rmse_time_s: [0.03, 0.01]}
    tbbes: {rmse_position_m: [0.05, 0.01], rmse_time_s: [0.04, 0.03]}

table4:  # Tabela 4: totals over all tests
  vg: {collisions: 3, mean_collision_speed_mps: 1.696, invasions: 67, mean_invasion_depth_m: 0.01363}
  tbb: {collisions: 3, mean_collision_speed_mps: 1.867, invasions: 28, mean_invasion_depth_m: 0.00373}
  tbbes: {collisions: 0, mean_collision_speed_mps: null, invasions: 70, mean_invasion_depth_m: 0.00686}

# Each scenario had 100 navigation tasks per strategy (chapter 4.4), so Table 4's totals
# are over 7 x 100 = 700 tasks per strategy.
tasks_per_scenario: 100

# The claims of chapter 5 with a number in the text (the rest are read off the tables).
stated:
  tbbes_vs_vg_time: {value: 0.85, section: "5.1", text: "Comparando com a técnica do VG temos uma redução global média de 15%, desconsiderando como caso fora da curva, o cenário da movimentação redirecionada (cena 3)"}
  tbbes_vs_vg_speed: {value: 1.25, section: "5.1", text: "a versão melhorada do TBBES apresentou em média uma melhoria de 25% na velocidade média, desconsiderando como caso fora da curva, o cenário da movimentação em torno da área do goleiro"}
  tbb_vs_tbbes_dispersion: {value: 1.61, section: "5.1", text: "a dispersão entre as trajetórias Bang-Bang simples TBB, em relação à versão melhorada TBBES é em média 61% maior"}
  vg_lowest_dispersion: {value: 0.67, section: "5.1", text: "tirando o cenário de movimentação simples sem outros robôs, no qual o TBBES representou uma redução de 33% em relação ao VG, para todos os outros cenários a menor dispersão presente foi a da técnica VG"}
  tbb_speed_like_vg: {section: "5.1", text: "Enquanto a versão simplificada do TBB apresenta velocidades similares a estratégia do VG"}
  tbbes_larger_rmse: {section: "5.2", text: "é notável que globalmente o TBBES possui um maior erro associado em módulo, tanto para velocidade quanto para a posição"}
  table4_safety: {section: "5.3", text: "não foram registradas colisões utilizando o TBBES ... a estratégia que menos invadiu a área do goleiro foi a técnica do TBB ... a vantagem do TBBES foi que a distância da invasão foi a metade do VG"}
