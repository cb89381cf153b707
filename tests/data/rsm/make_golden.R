# Makes the response-surface golden files in tests/data/rsm/ with R's lm, anova and drop1, an
# implementation independent of soilbin's (Eigen QR + Boost.Math).
#
#   Rscript tests/data/rsm/make_golden.R        (from the repository root; needs r-base-core)
#
# For every case it writes <case>.data.csv (natural factor columns and the response y, every number
# with 17 significant digits) and, per model, <case>.<model>.golden.csv with key,value rows:
#   coef.<term>.{estimate,se,t,p}          summary(lm)$coefficients
#   seq.<term>.{ss,f,p}, seq.Residual.{ss,df}   anova(lm): sequential (type I) sums of squares
#   partial.<term>.{ss,f,p}                drop1(lm, test = "F"): each term last (type III)
#   model.{ss,df,f,p}, r2, adj_r2, sigma, press, pred_r2
#   lof.{ss,df,f,p}, pe.{ss,df}            anova(lm, lm(y ~ factor(setting))) when replicates exist
#   stationary.{x<j>,predicted}, eigen.<j> quadratic models: x_s = -B^-1 b / 2, eigen(B) ascending
# Terms are named as soilbin names them: A, B, AB, A^2 (letters skip I). The tests read only the
# committed files; R is not needed to build or test soilbin.
options(digits = 17)
out_dir <- "tests/data/rsm"
letters_k <- c("A", "B", "C", "D", "E", "F", "G", "H", "J")

fmt <- function(x) sprintf("%.17g", x)

model_terms <- function(k, order) {
  terms <- list()
  for (j in 1:k) { p <- rep(0, k); p[j] <- 1; terms[[length(terms) + 1]] <- p }
  if (order != "linear") {
    for (i in 1:(k - 1)) for (j in (i + 1):k) {
      p <- rep(0, k); p[i] <- 1; p[j] <- 1; terms[[length(terms) + 1]] <- p
    }
  }
  if (order == "quadratic") {
    for (j in 1:k) { p <- rep(0, k); p[j] <- 2; terms[[length(terms) + 1]] <- p }
  }
  terms
}

term_name <- function(p) {
  s <- ""
  for (j in seq_along(p)) {
    if (p[j] == 0) next
    s <- paste0(s, letters_k[j])
    if (p[j] > 1) s <- paste0(s, "^", p[j])
  }
  s
}

golden <- function(case, x_natural, y, low, high, order) {
  k <- ncol(x_natural)
  coded <- sweep(sweep(x_natural, 2, (low + high) / 2), 2, (high - low) / 2, "/")
  terms <- model_terms(k, order)
  names <- sapply(terms, term_name)
  df <- data.frame(y = y)
  for (t in seq_along(terms)) {
    col <- rep(1, nrow(coded))
    for (j in 1:k) col <- col * coded[, j]^terms[[t]][j]
    df[[paste0("t", t)]] <- col
  }
  f <- as.formula(paste("y ~", paste(paste0("t", seq_along(terms)), collapse = " + ")))
  fit <- lm(f, data = df)
  keys <- c(); vals <- c()
  add <- function(k, v) { keys <<- c(keys, k); vals <<- c(vals, v) }
  cf <- summary(fit)$coefficients
  all_names <- c("intercept", names)
  for (i in seq_len(nrow(cf))) {
    add(paste0("coef.", all_names[i], ".estimate"), cf[i, 1])
    add(paste0("coef.", all_names[i], ".se"), cf[i, 2])
    add(paste0("coef.", all_names[i], ".t"), cf[i, 3])
    add(paste0("coef.", all_names[i], ".p"), cf[i, 4])
  }
  a <- anova(fit)
  for (i in seq_along(names)) {
    add(paste0("seq.", names[i], ".ss"), a[i, "Sum Sq"])
    add(paste0("seq.", names[i], ".f"), a[i, "F value"])
    add(paste0("seq.", names[i], ".p"), a[i, "Pr(>F)"])
  }
  add("seq.Residual.ss", a["Residuals", "Sum Sq"])
  add("seq.Residual.df", a["Residuals", "Df"])
  d1 <- drop1(fit, test = "F")
  for (i in seq_along(names)) {
    add(paste0("partial.", names[i], ".ss"), d1[i + 1, "Sum of Sq"])
    add(paste0("partial.", names[i], ".f"), d1[i + 1, "F value"])
    add(paste0("partial.", names[i], ".p"), d1[i + 1, "Pr(>F)"])
  }
  s <- summary(fit)
  add("model.ss", sum((fitted(fit) - mean(y))^2))
  add("model.df", s$fstatistic[["numdf"]])
  add("model.f", s$fstatistic[["value"]])
  add("model.p", pf(s$fstatistic[["value"]], s$fstatistic[["numdf"]], s$fstatistic[["dendf"]],
                    lower.tail = FALSE))
  add("r2", s$r.squared)
  add("adj_r2", s$adj.r.squared)
  add("sigma", s$sigma)
  press <- sum((residuals(fit) / (1 - hatvalues(fit)))^2)
  add("press", press)
  add("pred_r2", 1 - press / sum((y - mean(y))^2))
  setting <- factor(apply(round(coded, 9), 1, paste, collapse = ","))
  if (nlevels(setting) < length(y)) {
    full <- lm(y ~ setting)
    pe_ss <- sum(residuals(full)^2)
    add("pe.ss", pe_ss)
    add("pe.df", df.residual(full))
    if (nlevels(setting) > length(all_names)) {
      lo <- anova(fit, full)
      add("lof.ss", lo[2, "Sum of Sq"])
      add("lof.df", lo[2, "Df"])
      add("lof.f", lo[2, "F"])
      add("lof.p", lo[2, "Pr(>F)"])
    }
  }
  if (order == "quadratic") {
    b <- coef(fit)
    lin <- b[2:(k + 1)]
    B <- matrix(0, k, k)
    for (t in seq_along(terms)) {
      p <- terms[[t]]
      if (sum(p) != 2) next
      idx <- rep(which(p > 0), p[p > 0])
      if (idx[1] == idx[2]) B[idx[1], idx[1]] <- b[t + 1]
      else { B[idx[1], idx[2]] <- b[t + 1] / 2; B[idx[2], idx[1]] <- b[t + 1] / 2 }
    }
    xs <- -0.5 * solve(B, lin)
    for (j in 1:k) add(paste0("stationary.x", j), xs[j])
    add("stationary.predicted", b[1] + 0.5 * sum(xs * lin))
    ev <- sort(eigen(B, symmetric = TRUE)$values)
    for (j in 1:k) add(paste0("eigen.", j), ev[j])
  }
  write.csv(data.frame(key = keys, value = fmt(vals)),
            file.path(out_dir, paste0(case, ".", order, ".golden.csv")), row.names = FALSE,
            quote = FALSE)
}

write_data <- function(case, x, y, names) {
  d <- as.data.frame(x)
  colnames(d) <- names
  d$y <- y
  d[] <- lapply(d, fmt)
  write.csv(d, file.path(out_dir, paste0(case, ".data.csv")), row.names = FALSE, quote = FALSE)
}

# 1. The article's Table 3 design (5 factors, 28 runs) with a synthetic response: a known
#    quadratic in coded units plus N(0, 0.5^2) noise.
t3 <- read.csv("sample_data/doe/table3_ccd.csv")
x3 <- as.matrix(t3[, 2:6])
low3 <- c(1e6, 0.10, 0.01, 0.00, 0.00)
high3 <- c(1e7, 0.60, 0.60, 0.01, 1.00)
c3 <- sweep(sweep(x3, 2, (low3 + high3) / 2), 2, (high3 - low3) / 2, "/")
set.seed(20261213)
y3 <- 30 + 3 * c3[, 1] - 2 * c3[, 2] + 1.5 * c3[, 3] + 0.5 * c3[, 4] - c3[, 5] +
  0.8 * c3[, 1] * c3[, 2] - 0.6 * c3[, 3] * c3[, 5] - 2 * c3[, 1]^2 - 1.2 * c3[, 2]^2 +
  0.4 * c3[, 4]^2 + rnorm(nrow(c3), sd = 0.5)
y3 <- as.numeric(fmt(y3))
write_data("table3_synthetic", x3, y3, colnames(t3)[2:6])
for (m in c("linear", "2fi", "quadratic")) golden("table3_synthetic", x3, y3, low3, high3, m)

# 2. The article's measured and DEM draft (Table 6) and rupture area (Table 7), 12 conditions.
for (tab in list(list("draft", "table6_draft.csv", "exp_mean_N", "dem_mean_N"),
                 list("rupture", "table7_rupture.csv", "exp_mean_mm2", "dem_mean_mm2"))) {
  t <- read.csv(file.path("sample_data/doe", tab[[2]]))
  x <- as.matrix(t[, c("speed_mm_s", "depth_mm")])
  for (col in c(tab[[3]], tab[[4]])) {
    case <- paste0(tab[[1]], "_", col)
    write_data(case, x, t[[col]], c("speed_mm_s", "depth_mm"))
    for (m in c("linear", "2fi", "quadratic")) golden(case, x, t[[col]], c(350, 100), c(450, 250), m)
  }
}

# 3. A rotatable CCD in 3 factors with 6 centre points (20 runs): lack of fit with 5 and 5 df.
f3 <- as.matrix(expand.grid(A = c(-1, 1), B = c(-1, 1), C = c(-1, 1)))
al <- 8^0.25
ax <- rbind(c(-al, 0, 0), c(al, 0, 0), c(0, -al, 0), c(0, al, 0), c(0, 0, -al), c(0, 0, al))
cc <- rbind(f3, ax, matrix(0, 6, 3))
low <- c(10, 0.2, 100); high <- c(20, 0.4, 300)
xn <- sweep(sweep(cc, 2, (high - low) / 2, "*"), 2, (low + high) / 2, "+")
set.seed(7)
y <- 50 + 4 * cc[, 1] - 3 * cc[, 2] + 2 * cc[, 3] + 1.5 * cc[, 1] * cc[, 3] - 2.5 * cc[, 1]^2 -
  1.5 * cc[, 2]^2 - 1 * cc[, 3]^2 + 0.3 * cc[, 1]^3 + rnorm(20, sd = 1)
y <- as.numeric(fmt(y))
xn <- matrix(as.numeric(fmt(xn)), ncol = 3)
write_data("ccd3_rotatable", xn, y, c("temp", "ratio", "speed"))
for (m in c("linear", "2fi", "quadratic")) golden("ccd3_rotatable", xn, y, low, high, m)

# 4. A Box-Behnken design in 3 factors with 3 centre points (15 runs).
bb <- rbind(as.matrix(expand.grid(a = c(-1, 1), b = c(-1, 1)))[, c(1, 2)] %*% rbind(c(1, 0, 0), c(0, 1, 0)),
            as.matrix(expand.grid(a = c(-1, 1), b = c(-1, 1))) %*% rbind(c(1, 0, 0), c(0, 0, 1)),
            as.matrix(expand.grid(a = c(-1, 1), b = c(-1, 1))) %*% rbind(c(0, 1, 0), c(0, 0, 1)),
            matrix(0, 3, 3))
set.seed(11)
yb <- 10 + bb[, 1] + 2 * bb[, 2] - 0.5 * bb[, 3] + 0.7 * bb[, 1] * bb[, 2] + 1.2 * bb[, 1]^2 +
  0.8 * bb[, 3]^2 + rnorm(15, sd = 0.3)
yb <- as.numeric(fmt(yb))
write_data("bbd3", bb, yb, c("x1", "x2", "x3"))
for (m in c("linear", "2fi", "quadratic")) golden("bbd3", bb, yb, c(-1, -1, -1), c(1, 1, 1), m)
